#!/usr/bin/env python3
"""Movebank exports for the command-line tests, written from scratch (no recording is copied), and the checks that
need arithmetic CMake does not have. Standard library only.

  movebank_export.py accuracy GPS_CSV OUT_CSV
      reckon's gps.csv as an e-obs Movebank export with its accuracy attributes, cycling per fix through: the
      receiver's estimate (from h_acc_m) with an HDOP of 9, an HDOP of 1.5 alone, an HDOP of 5 alone, nothing with 3
      satellites. Prints what reckon must find with uere_m = 4 and max_h_acc_m = 10, computed here:
      "kept K, dropped D (accuracy > 10.0 m), M without accuracy (kept)" and the 3-satellite count.
"""
import csv
import datetime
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


if __name__ == "__main__":
    accuracy(sys.argv[2], sys.argv[3])
