#!/bin/sh
# Builds the fuzz targets (clang, ASan + UBSan + float-cast-overflow), seeds each corpus from data/, and runs every
# target for a bounded time. Usage: fuzz/run.sh [SECONDS_PER_TARGET (default 60)] [BUILD_DIR (default build-fuzz)]
# [TARGET...] (default: all of csv_readers time_parse deployment_toml study_toml phyphox_folder eobs_bursts). The corpus each
# run grows is kept in BUILD_DIR/corpus, so a second run continues where the first stopped. RECKON_FUZZ_RUNS=N
# stops each target after N executions instead, if it gets there first (docs/fuzzing.md, "Executions reached").
# Prints executions per target; exits non-zero if any target found a crash (its input is kept in BUILD_DIR/crashes).
set -eu
seconds=${1:-60}
build=${2:-build-fuzz}
shift $(( $# < 2 ? $# : 2 ))
targets=${*:-csv_readers time_parse deployment_toml study_toml phyphox_folder eobs_bursts}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
if [ ! -f "$build/CMakeCache.txt" ]; then
  CXX=clang++-14 CC=clang-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DRECKON_FUZZ=ON > /dev/null
fi
cmake --build "$build" -j2 --target fuzzers > /dev/null

# Seeds: the heads of the real files in data/ (enough rows for every row rule), and descriptions beside them.
seeds="$build/seeds"
rm -rf "$seeds"
mkdir -p "$seeds/csv_readers" "$seeds/time_parse" "$seeds/deployment_toml" "$seeds/study_toml" "$seeds/phyphox_folder" \
  "$seeds/eobs_bursts"
t1=data/sample/d01/t1
phone=data/fixtures/phyphox-walk-toulouse
seal=data/fixtures/furseal-trackreconstruction
seed_csv() {  # seed_csv SELECTOR FILE NAME [SED] [LINES]: the selector byte, then the file's first 40 (LINES) lines.
  { printf "\\$(printf %03o "$1")"; head -"${5:-40}" "$2" | sed "${4:-}"; } > "$seeds/csv_readers/$3"
}
seed_csv 0 $t1/gps.csv gps
seed_csv 1 $phone/Location.csv location 's/"Time (s)"/time/;s/"Latitude (°)"/lat_deg/;s/"Longitude (°)"/lon_deg/;s/"Velocity (m\/s)"/speed_mps/'
seed_csv 2 $t1/accel.csv accel_g
seed_csv 3 $phone/Accelerometer.csv accel_mps2 's/"Time (s)"/time/;s/"X (m\/s^2)"/x/;s/"Y (m\/s^2)"/y/;s/"Z (m\/s^2)"/z/'
# The fur seal's rows in Unix seconds (the first 120 lie in 01:18:55-01:19:02), 16 to a second as its logger writes
# them; the depth seeds take 120 rows, for the 7 depth values (one a second) that a depth rate's 6 s window needs.
seal_seconds='1s/.*/time,Depth,x,y,z,a,b,c/;s/^"22-Jul-2009","01:18:5\([0-9]\)"/124822553\1/;s/^"22-Jul-2009","01:19:0\([0-9]\)"/124822554\1/'
seed_csv 4 $seal/rawdata.csv whole_seconds "$seal_seconds"
seed_csv 12 $seal/rawdata.csv depth "$seal_seconds" 120
# The same as pressure (28), and with a one-epoch window on 0.5 s epochs (108): fuzz/csv_readers.cc's selector bits.
seed_csv 28 $seal/rawdata.csv pressure "$seal_seconds" 120
seed_csv 108 $seal/rawdata.csv depth_short_window "$seal_seconds" 120
seed_csv 5 $seal/rawdata.csv columns 's/MagSurge/A/;s/MagSway/B/;s/MagHeave/C/'
printf '\006time,vedba_g,acc_x_g,acc_y_g,acc_z_g,mag_x,mag_y,mag_z\n1700038800.0,0.0487,0.8785,0.0418,-0.4761,-686.32,182.87,-127.05\n1700038802.0,0.1974,0.9646,0.0976,-0.2562,-672.71,248.08,-174.27\n' > "$seeds/csv_readers/epochs"
seed_csv 7 $t1/truth.csv truth
printf '%s\n%s' '' '2023-11-14T22:13:20.02Z' > "$seeds/time_parse/iso"
printf '%s\n%s' '' '1700000000.02' > "$seeds/time_parse/unix"
printf '%s\n%s' '%d-%b-%Y %H:%M:%S' '22-Jul-2009 01:18:55' > "$seeds/time_parse/declared"
printf '%s\n%s' '%Y/%m/%d %H:%M:%S' '2023/11/14 22:13:20.25' > "$seeds/time_parse/slashes"
printf '%s\n%s' '%d.%m.%Y %H:%M:%S' '22.07.2009 12:30:05,250' > "$seeds/time_parse/decimal_comma"
printf '%s\n%s' '' '2023-11-14T22:13:20,25Z' > "$seeds/time_parse/iso_comma"
i=0
for toml in $(find data -name '*.toml'); do
  i=$((i + 1))
  cp "$toml" "$seeds/deployment_toml/data$i.toml"
  cp "$toml" "$seeds/study_toml/data$i.toml"
done
# Descriptions of the recordings the deployment target writes beside its input (fuzz/deployment_toml.cc).
printf 'id = "r"\n[files]\ngps = "gps.csv"\naccel = "accel.csv"\nmag = "mag.csv"\n[accel]\nunits = "g"\naxes = ["+y", "-x", "+z"]\n[mag]\ncalibration = "deployment"\n' > "$seeds/deployment_toml/reckon.toml"
printf 'id = "e"\nepoch_s = 2\n[files]\ngps = "gps.csv"\nepochs = "epochs.csv"\n[mag]\ncalibration = "none"\n' > "$seeds/deployment_toml/epochs.toml"
printf 'id = "c"\nformat = "columns"\n[accel]\nfile = "raw.csv"\ntime_columns = ["Date", "Time"]\ntime_format = "%%d-%%b-%%Y %%H:%%M:%%S"\ncolumns = ["A", "B", "C"]\nunits = "m/s2"\nrate_hz = 2\n[mag]\nfile = "raw.csv"\ntime_columns = ["Date", "Time"]\ntime_format = "%%d-%%b-%%Y %%H:%%M:%%S"\ncolumns = ["A", "B", "C"]\nrate_hz = 2\ncalibration = "deployment"\n[gps]\nfile = "gps.csv"\n' > "$seeds/deployment_toml/columns.toml"
printf 'id = "p"\nformat = "phyphox"\n[files]\nfolder = "phone"\n[accel]\naxes = "+y,+x,-z"\n' > "$seeds/deployment_toml/phyphox.toml"
# An e-obs export of two bursts and a fix (the selector byte first: 1 chooses the animal "Anna").
printf '\001timestamp,location-long,location-lat,sensor-type,individual-local-identifier,eobs:acceleration-axes,eobs:acceleration-sampling-frequency-per-axis,eobs:accelerations-raw\n2021-05-01 10:00:00.000,,,acceleration,Anna,XYZ,10,2148 2098 1048 1948 2098 1048\n2021-05-01 10:00:30.000,8.1,47.7,gps,Anna,,,\n2021-05-01 10:01:00.000,,,acceleration,Anna,XYZ,10,2148 1998 1048 1948 1998 1048\n' > "$seeds/eobs_bursts/bursts"
# Magnetometer bursts of the same layout (the selector byte 3: Anna's, read as magnetometer bursts).
printf '\003timestamp,location-long,location-lat,sensor-type,individual-local-identifier,mag:magnetic-field-axes,mag:magnetic-field-sampling-frequency-per-axis,mag:magnetic-fields-raw,mag:magnetic-field-raw-x\n2021-05-01 10:00:00.000,,,magnetometer,Anna,ZXY,4,40 30 5 41 31 6\n2021-05-01 10:00:30.000,8.1,47.7,gps,Anna,,,,\n2021-05-01 10:01:00.000,,,magnetometer,Anna,XYZ,4,-120.5 33 410 -121 34 409.5\n' > "$seeds/eobs_bursts/mag_bursts"
# Movebank magnetometer rows (selector 3: [mag] layout = "movebank", Anna's rows), beside a burst, a fix and another
# animal's row; and a row holding a burst cell of the magnetometer (mag:magnetic-fields-raw), read as bursts.
mag_header='event-id,timestamp,location-long,location-lat,sensor-type,individual-local-identifier,eobs:acceleration-axes,eobs:acceleration-sampling-frequency-per-axis,eobs:accelerations-raw,mag:magnetic-field-raw-x,mag:magnetic-field-raw-y,mag:magnetic-field-raw-z'
mag_rows='1,2023-11-15 09:00:00.000,,,acceleration,Anna,XYZ,10,2148 2098 1048 1948 2098 1048,,,\n2,2023-11-15 09:00:00.000,,,magnetometer,Anna,,,,30.0,5.0,40.0\n3,2023-11-15 09:00:00.100,,,magnetometer,Anna,,,,30.5,5.1,39.8\n4,2023-11-15 09:00:00.100,,,magnetometer,Bert,,,,31.0,5.0,40.0\n5,2023-11-15 09:00:00.200,,,magnetometer,Anna,,,,29.7,4.9,40.3\n6,2023-11-15 09:00:00.300,8.1,47.7,gps,Anna,,,,,,\n7,2023-11-15 09:00:00.300,,,magnetometer,Anna,,,,30.1,5.2,40.1\n'
printf "\003$mag_header\n$mag_rows" > "$seeds/eobs_bursts/mag_rows"
printf "\002$mag_header\n$(printf "$mag_rows" | grep -v Bert)\n" > "$seeds/eobs_bursts/mag_rows_one_animal"
printf "\003$mag_header,mag:magnetic-fields-raw\n2,2023-11-15 09:00:00.000,,,magnetometer,Anna,,,,,,,30 5 40 30 5 40\n" \
  > "$seeds/eobs_bursts/mag_burst_cell"
# A description of dive.csv's depth gauge, as data/fixtures/furseal-trackreconstruction/deployment-depth.toml
# declares the fur seal's (that one's files are not beside the target's input), in metres and as pressure.
printf 'id = "d"\n[files]\ngps = "gps.csv"\naccel = "dive.csv"\nmag = "mag.csv"\n[accel]\nunits = "g"\ndepth_m_column = "depth"\ndepth_rate_window_s = 6\n[mag]\ncalibration = "none"\n' > "$seeds/deployment_toml/depth.toml"
printf 'id = "d"\n[files]\ngps = "gps.csv"\naccel = "dive.csv"\nmag = "mag.csv"\n[accel]\npressure_dbar_column = "pressure"\n[mag]\ncalibration = "none"\n' > "$seeds/deployment_toml/pressure.toml"
printf 'name = "s"\n[[deployment]]\npath = "d1/deployment.toml"\nindividual = "a"\ntrial = "t1"\n' > "$seeds/study_toml/manifest.toml"
{
  head -30 $phone/Accelerometer.csv; printf '\n===\n'; head -10 $phone/Location.csv; printf '\n===\n'
  head -20 $phone/Magnetometer.csv; printf '\n===\n'
  printf '"event","experiment time","system time","system time text"\n"START",0.0,1700000000.0,"x"\n"PAUSE",0.1,1700000000.1,"x"\n"START",0.1,1700000100.0,"x"\n'
} > "$seeds/phyphox_folder/walk"

status=0
mkdir -p "$build/crashes"
printf '%-18s %12s %10s %s\n' target executions exec/s result
for target in $targets; do
  corpus="$build/corpus/$target"
  mkdir -p "$corpus"
  log="$build/$target.log"
  scratch=$(mktemp -d /dev/shm/reckon-fuzz.XXXXXX 2>/dev/null || mktemp -d)
  if RECKON_FUZZ_SCRATCH="$scratch" "$build/fuzz/fuzz_$target" "$corpus" "$seeds/$target" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 -artifact_prefix="$build/crashes/$target-" \
      ${RECKON_FUZZ_RUNS:+-runs="$RECKON_FUZZ_RUNS"} \
      > "$log" 2>&1; then
    result=ok
  else
    result="CRASH (see $log)"
    status=1
  fi
  rm -rf "$scratch"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  printf '%-18s %12s %10s %s\n' "$target" "${runs:-?}" "${rate:-?}" "$result"
done
exit $status
