#!/usr/bin/env python3
"""Movebank exports for the command-line tests, written from scratch (no recording is copied), and the checks that
need arithmetic CMake does not have. Standard library only.

  movebank_export.py accuracy GPS_CSV OUT_CSV
      reckon's gps.csv as an e-obs Movebank export with its accuracy attributes, cycling per fix through: the
      receiver's estimate (from h_acc_m) with an HDOP of 9, an HDOP of 1.5 alone, an HDOP of 5 alone, nothing with 3
      satellites. Prints what reckon must find with uere_m = 4 and max_h_acc_m = 10, computed here:
      "kept K, dropped D (accuracy > 10.0 m), M without accuracy (kept)" and the 3-satellite count.
  movebank_export.py eobs OUT_DIR
      a synthetic e-obs export (export.csv: bursts and GPS rows of Anna, a burst of Bert) and a magnetometer file
      (mag.csv) around it; prints the VeDBA every complete 2 s window must have, the epoch count and the duty cycle.
  movebank_export.py eobs-mag OUT_DIR
      as eobs, and export_mag.csv: the same export with the magnetometer of mag.csv as its magnetometer rows
      (mag:magnetic-field-raw-x, -y, -z, one sample per row), Anna's rows in time order, then Bert's (one of each
      sensor), as Movebank sorts an export by animal and time.
  movebank_export.py eobs-magbursts OUT_DIR
      as eobs, and export_magb.csv: the same export with the magnetometer of mag.csv as magnetometer bursts, one
      beside each acceleration burst (same start, rate and length: mag:magnetic-fields-raw, interleaved as
      mag:magnetic-field-axes = ZXY says, mag:magnetic-field-sampling-frequency-per-axis), and a burst of Bert's.
  movebank_export.py check-vedba EPOCHS_CSV VEDBA_G COUNT
      every epoch's vedba_g equals VEDBA_G as written (5 decimals: within 5e-6 g), and there are COUNT epochs.
"""
import csv
import datetime
import math
import os
import sys

UERE_M = 4.0
MAX_H_ACC_M = 10.0


def stamp(t_s):
    """Movebank's timestamp: yyyy-MM-dd HH:mm:ss.SSS, UTC."""
    ms = int(round(t_s * 1000.0))
    d = datetime.datetime(1970, 1, 1) + datetime.timedelta(milliseconds=ms)
    return d.strftime("%Y-%m-%d %H:%M:%S") + ".%03d" % (ms % 1000)


def accuracy(gps_csv, out_csv):
    header = ("timestamp,location-long,location-lat,sensor-type,individual-local-identifier,"
              "eobs:horizontal-accuracy-estimate,gps:hdop,gps:satellite-count\n")
    kept = dropped = missing = few = 0
    with open(gps_csv) as f, open(out_csv, "w") as out:
        out.write(header)
        for i, row in enumerate(csv.DictReader(f)):
            kind = i % 4
            own, hdop, sats = "", "", "8"
            if kind == 0:
                own, hdop = row["h_acc_m"], "9.0"   # The estimate wins: HDOP x UERE would be 36 m.
                h_acc = float(own)
            elif kind == 1:
                hdop, h_acc = "1.5", 1.5 * UERE_M
            elif kind == 2:
                hdop, h_acc = "5.0", 5.0 * UERE_M
            else:
                sats, h_acc = "3", None
                few += 1
            if h_acc is None:
                missing += 1
                kept += 1
            elif h_acc > MAX_H_ACC_M:
                dropped += 1
            else:
                kept += 1
            out.write("%s,%s,%s,gps,d01,%s,%s,%s\n" % (stamp(float(row["time"])), row["lon_deg"], row["lat_deg"],
                                                      own, hdop, sats))
    print("kept %d, dropped %d (accuracy > %.1f m), %d without accuracy (kept);%d" %
          (kept, dropped, MAX_H_ACC_M, missing, few), end="")


# The synthetic e-obs tag: zero_count 2048, 0.001 g per count. Per burst of 8 s at 10 Hz from a whole second: X
# alternates +-100 counts (+-0.1 g), Y runs +50, +50, -50, -50 counts (+-0.05 g), Z is -1000 counts (-1 g, level).
T0_S = 1700038800.0
BURSTS, PERIOD_S, SAMPLES, RATE_HZ = 30, 60.0, 80, 10.0


def burst_cell():
    counts = []
    for i in range(SAMPLES):
        x = 2048 + (100 if i % 2 == 0 else -100)
        y = 2048 + (50 if i % 4 < 2 else -50)
        counts += [x, y, 1048]
    return " ".join(str(c) for c in counts)


def eobs(out_dir):
    os.makedirs(out_dir, exist_ok=True)
    cell = burst_cell()
    with open(out_dir + "/export.csv", "w") as out:
        out.write("event-id,timestamp,location-long,location-lat,sensor-type,individual-local-identifier,"
                  "eobs:horizontal-accuracy-estimate,eobs:acceleration-axes,"
                  "eobs:acceleration-sampling-frequency-per-axis,eobs:accelerations-raw\n")
        event = 1
        for k in range(BURSTS):
            t = T0_S + k * PERIOD_S
            out.write("%d,%s,,,acceleration,Anna,,XYZ,%g,%s\n" % (event, stamp(t), RATE_HZ, cell))
            # A fix inside the burst, walking north about 1 m/s.
            out.write("%d,%s,-0.24,%.7f,gps,Anna,3.0,,,\n" % (event + 1, stamp(t + 1.0), 51.76 + k * 60.0 / 111320.0))
            event += 2
        out.write("%d,%s,,,acceleration,Bert,,XYZ,10,2048 2048 1048\n" % (event, stamp(T0_S)))
    with open(out_dir + "/mag.csv", "w") as out:
        out.write("time,x,y,z\n")
        for i in range(int((BURSTS * PERIOD_S) * RATE_HZ)):
            out.write("%.1f,30.0,5.0,40.0\n" % (T0_S + i / RATE_HZ))
    vedba_g = math.sqrt(0.1 ** 2 + 0.05 ** 2)  # Per axis the window's variance: 0.1², 0.05², 0.
    epochs = BURSTS * int(SAMPLES / RATE_HZ // 2)
    burst_s = (SAMPLES - 1) / RATE_HZ
    span_s = (BURSTS - 1) * PERIOD_S + burst_s
    duty = 100.0 * BURSTS * burst_s / span_s
    print("%.12f;%d;accel %.1f %% of the time (%d bursts, median %.1f s every %.1f s)" %
          (vedba_g, epochs, duty, BURSTS, burst_s, PERIOD_S), end="")


def eobs_export(out_dir):
    """Writes the eobs export and returns its header and rows, for the magnetometer's layouts to extend."""
    eobs(out_dir)
    with open(out_dir + "/export.csv") as f:
        header = f.readline().rstrip("\n")
        return header, [line.rstrip("\n") for line in f]


def eobs_mag(out_dir):
    header, rows = eobs_export(out_dir)
    extra = ",mag:magnetic-field-raw-x,mag:magnetic-field-raw-y,mag:magnetic-field-raw-z"
    anna, bert = [], []
    for line in rows:
        (bert if ",Bert," in line else anna).append((line.split(",")[1], line + ",,,"))
    with open(out_dir + "/mag.csv") as f:
        next(f)
        for line in f:
            t, x, y, z = line.rstrip("\n").split(",")
            anna.append((stamp(float(t)), "0,%s,,,magnetometer,Anna,,,,,%s,%s,%s" % (stamp(float(t)), x, y, z)))
    bert.append((stamp(T0_S), "0,%s,,,magnetometer,Bert,,,,,1.0,2.0,3.0" % stamp(T0_S)))
    with open(out_dir + "/export_mag.csv", "w") as out:
        out.write(header + extra + "\n")
        # Stable: at one timestamp the export's own order (the burst, then the magnetometer sample) is kept.
        for _, line in sorted(anna, key=lambda r: r[0]) + bert:
            out.write(line + "\n")


def eobs_magbursts(out_dir):
    header, rows = eobs_export(out_dir)
    extra = ",mag:magnetic-field-axes,mag:magnetic-field-sampling-frequency-per-axis,mag:magnetic-fields-raw"
    # mag.csv's field is (30, 5, 40) at every sample; in Z, X, Y order that is 40 30 5.
    cell = " ".join(["40.0 30.0 5.0"] * SAMPLES)
    with open(out_dir + "/export_magb.csv", "w") as out:
        out.write(header + extra + "\n")
        for line in rows:
            out.write(line + ",,,\n")
            if ",acceleration,Anna," in line:  # The magnetometer's burst right after the accelerometer's.
                t = line.split(",")[1]
                out.write("0,%s,,,magnetometer,Anna,,,,,ZXY,%g,%s\n" % (t, RATE_HZ, cell))
        out.write("0,%s,,,magnetometer,Bert,,,,,XYZ,10,1 2 3\n" % stamp(T0_S))


def check_vedba(epochs_csv, vedba_g, count):
    with open(epochs_csv) as f:
        rows = list(csv.DictReader(f))
    bad = [r for r in rows if abs(float(r["vedba_g"]) - float(vedba_g)) > 5.0000001e-6]
    if len(rows) != int(count) or bad:
        print("%d epochs (expected %s); %d with a VeDBA other than %s, the first: %s" %
              (len(rows), count, len(bad), vedba_g, bad[0] if bad else "-"))
        return 1
    return 0


if __name__ == "__main__":
    if sys.argv[1] == "accuracy":
        accuracy(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "eobs":
        eobs(sys.argv[2])
    elif sys.argv[1] == "eobs-mag":
        eobs_mag(sys.argv[2])
    elif sys.argv[1] == "eobs-magbursts":
        eobs_magbursts(sys.argv[2])
    else:
        sys.exit(check_vedba(sys.argv[2], sys.argv[3], sys.argv[4]))
