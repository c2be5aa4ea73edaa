#!/bin/bash
# Issue 13's table of hostile input, faults and concurrent runs, reproduced as the issue wrote it, with the binary
# given (docs/hostile_input.md has the results and the test that holds each case). Prints one line per case:
# what | exit status | seconds | the last lines of its messages. The tests in tests/apps/ are the checks; this is
# for a person comparing the binary with the issue. Needs root for the device and the small tmpfs (skipped else).
#
#   scripts/hostile_audit.sh [RECKON (default build/apps/reckon)] [SCRATCH (default /tmp/reckon-hostile-audit)]
root=$(cd "$(dirname "$0")/.." && pwd)
R=$(realpath "${1:-$root/build/apps/reckon}")
D=$root/data
A=${2:-/tmp/reckon-hostile-audit}; rm -rf "$A"; mkdir -p "$A"; cd "$A" || exit 1
cp -r $D/sample/d01/t1 t
row() {  # row NAME CMD...
  local name=$1; shift
  local s=$(date +%s.%N)
  timeout 120 "$@" > out.txt 2>&1; local rc=$?
  local e=$(date +%s.%N)
  printf '%s | %s | %.1f | %s\n' "$name" "$rc" "$(echo "$e - $s" | bc)" "$(grep -v '^$' out.txt | tail -n 2 | tr '\n' ' ' | cut -c1-230)"
}
fresh() { rm -rf $1; cp -r $D/sample/d01/t1 $1; }
editrow() { # editrow FILE LINE(0=last) SED
  local n=$2; [ "$n" = 0 ] && n=$(wc -l < $1); sed -i "${n}s/$3/" $1; }
# special files as --out
mknod nul c 1 3 2>/dev/null && row "--out onto a char device" $R epochs t/deployment.toml --out nul; stat -c '  (now: %F)' nul
mkfifo fo; row "--out onto a FIFO" $R epochs t/deployment.toml --out fo; stat -c '  (now: %F)' fo
ln -s elsewhere.csv ln; row "--out onto a symlink" $R epochs t/deployment.toml --out ln; stat -c '  (now: %F)' ln
# one far-off time stamp
fresh a; editrow a/accel.csv 0 '^[0-9.]*/4102444800'; row "last accel row 4102444800" $R epochs a/deployment.toml --out a.csv
fresh a; editrow a/accel.csv 0 '^[0-9.]*/1e20'; row "last accel row 1e20" $R epochs a/deployment.toml --out a.csv
fresh a; editrow a/gps.csv 2 '^[0-9.]*/946684800'; row "gps row 946684800, epochs" $R epochs a/deployment.toml --out a.csv
row "gps row 946684800, run gps" $R run a/deployment.toml --method gps --out arun
row "gps row 946684800, run smoother" $R run a/deployment.toml --out arun2
row "--epoch-s 1e-9" $R epochs t/deployment.toml --epoch-s 1e-9 --out e.csv
cp -r $D/fixtures/phyphox-walk-toulouse ph; mkdir -p ph/meta; printf '"event","experiment time","system time","system time text"\n"START",0.0,1700000100.0,"x"\n"PAUSE",5.0,1700000105.0,"x"\n"START",5.0,1700000000.0,"x"\n' > ph/meta/time.csv
row "phyphox second START earlier" $R epochs ph --accel-axes +y,+x,-z --max-h-acc-m 50 --out ph.csv
# FIFO as an input
mkfifo t/ff
for k in accel truth; do sed "s/$k = \"[a-z_]*\.csv\"/$k = \"ff\"/" t/deployment.toml > t/f-$k.toml; done
row "FIFO as accel" $R epochs t/f-accel.toml --out f1.csv
row "FIFO as truth (epochs)" $R epochs t/f-truth.toml --out f2.csv
row "FIFO as truth (run)" $R run t/f-truth.toml --method gps --out f2run
row "FIFO as the TOML" $R epochs t/ff --out f3.csv
row "FIFO as the study" $R compare t/ff --out f4
rm t/ff
# outputs onto inputs
sha=$(sha256sum t/accel.csv); row "epochs --out t/accel.csv" $R epochs t/deployment.toml --out t/accel.csv; [ "$sha" = "$(sha256sum t/accel.csv)" ] && echo "  (accel.csv unchanged)"
cp -r $D/sample S; sha=$(sha256sum S/run.json); row "compare S --out S" $R compare S --out S --no-figures; [ "$sha" = "$(sha256sum S/run.json)" ] && echo "  (run.json unchanged)"
row "run --out onto the TOML's folder" $R run t/deployment.toml --method gps --out t
# two runs into one --out
( $R compare $D/sample --out both --no-figures --fixes-per-hour 12 --threads 1 --seed 1 > b1.txt 2>&1; echo $? > b1.rc ) &
( $R compare $D/sample --out both --no-figures --fixes-per-hour 12 --threads 1 --seed 2 > b2.txt 2>&1; echo $? > b2.rc ) &
wait; echo "two compares at once | $(cat b1.rc) $(cat b2.rc) | - | $(cat b1.txt b2.txt | grep -i 'another\|lock' | head -1 | cut -c1-200)"; ls both | tr '\n' ' '; echo; ls both/tracks | wc -l
# impossible values
fresh v; editrow v/accel.csv 5 ',[^,]*$/,123456789012345678901234567890'; row "30-digit accel" $R epochs v/deployment.toml --out v.csv
fresh v; sed -n 1p v/gps.csv > /dev/null; awk -F, -v OFS=, 'NR==5{$5=-1.5}1' $D/sample/d01/t1/gps.csv > v/gps.csv; row "negative gps speed" $R epochs v/deployment.toml --out v.csv
fresh v; awk -F, -v OFS=, 'NR==5{$4=-2}1' $D/sample/d01/t1/gps.csv > v/gps.csv; row "negative h_acc" $R epochs v/deployment.toml --out v.csv
fresh v; awk -F, -v OFS=, 'NR==5{$2=91}1' $D/sample/d01/t1/truth.csv > v/truth.csv; row "truth lat 91 (run)" $R run v/deployment.toml --method gps --out vrun
fresh v; awk -F, -v OFS=, 'NR==7{$4=1e308}1' $D/sample/d01/t1/mag.csv > v/mag.csv; row "mag 1e308" $R epochs v/deployment.toml --out v.csv
fresh v; awk -F, -v OFS=, 'NR>1{$2=0;$3=0;$4=0}1' $D/sample/d01/t1/accel.csv > v/accel.csv; row "all-zero accel" $R epochs v/deployment.toml --out v.csv
fresh v; awk -F, -v OFS=, 'NR>1{$2=0;$3=0;$4=0}1' $D/sample/d01/t1/mag.csv > v/mag.csv; row "all-zero mag" $R epochs v/deployment.toml --out v.csv
$R simulate --long-days 0.1 --seed 3 --out long > /dev/null 2>&1
for vb in 1.2e29 -0.5; do rm -rf l; cp -r long l; awk -F, -v OFS=, -v b=$vb 'NR==3{$2=b}1' long/epochs.csv > l/epochs.csv; row "VeDBA $vb in epochs.csv" $R epochs l/deployment.toml --out l.csv; done
# options
T=t/deployment.toml
for m in -1,-5 1e308,1e308; do row "run --speed-model $m" $R run $T --method dr --speed-model $m --out o; done
for f in 0 -1 nan; do row "run --fixes-per-hour $f" $R run $T --fixes-per-hour $f --out o; done
row "run --cross-validate -1" $R run $T --cross-validate -1 --out o
for o in --epoch-s --gap-s --max-h-acc-m --stationary-vedba-g; do row "epochs $o nan" $R epochs $T $o nan --out o.csv; done
for m in 0 -1 nan; do row "simulate --minutes $m" $R simulate --minutes $m --out o; done
row "compare --seed -1" $R compare $D/sample --seed -1 --out o
row "simulate --seed -1" $R simulate --seed -1 --out o
row "compare --outlier-max-m 1e300" $R compare $D/sample --outlier-max-m 1e300 --out o
fresh e9; sed -i 's/epoch_s = 2.0/epoch_s = 1e9/' e9/deployment.toml; row "epoch_s = 1e9" $R epochs e9/deployment.toml --out e9.csv
row "usage: unknown option" $R epochs $T --no-such --out o.csv
row "usage: no subcommand" $R
row "usage: unknown subcommand" $R frobnicate
row "usage: missing positional" $R epochs --out o.csv
row "usage: option without value" $R run $T --method
row "usage: extra positional" $R epochs $T extra --out o.csv
row "usage: --threads x" $R run $T --threads x --out o
row "usage: batch no args" $R batch
[ -e o ] && echo "  (o exists!)"
# study manifest
mkdir -p m1 m2; printf 'name = "s"\n[[deployment]]\npath = "%s"\nindividal = "zz"\n' $D/fixtures/furseal-trackreconstruction/deployment.toml > m1/study.toml
row "manifest typo individal" $R compare m1/study.toml --out mo
printf 'name = "s"\n' > m2/study.toml; row "manifest without [[deployment]]" $R compare m2/study.toml --out mo
# messages
fresh g; awk -F, -v OFS=, 'NR==6{$3=200}1' $D/sample/d01/t1/gps.csv > g/gps.csv; row "gps lon 200 (line?)" $R epochs g/deployment.toml --out g.csv
fresh g; printf '\xef\xbb\xbf' > g/gps.csv; cat $D/sample/d01/t1/gps.csv >> g/gps.csv; row "BOM before gps header" $R epochs g/deployment.toml --out g.csv
fresh g; head -c 10000000 /dev/urandom | tr -d '\n' > g/gps.csv; printf '\n1,2\n' >> g/gps.csv; row "10 MB binary header" $R epochs g/deployment.toml --out g.csv; echo "  (stderr bytes: $(wc -c < out.txt))"
fresh g; sed -i 's|gps = "gps.csv"|gps = "/etc/passwd"|' g/deployment.toml; row "gps = /etc/passwd" $R epochs g/deployment.toml --out g.csv
row "/dev/zero as the TOML" $R epochs /dev/zero --out z.csv
row "--accel-units kg" $R epochs $T --accel-units kg --out k.csv
# faults
mkdir -p small; if mount -t tmpfs -o size=100k tmpfs small 2>/dev/null; then
  row "run on a 100 KB tmpfs" $R run $T --method smoother --out small/r; ls -A small | tr '\n' ' '; echo
  row "compare on a 100 KB tmpfs" $R compare $D/sample --out small/c --no-figures --fixes-per-hour 12; ls -A small | tr '\n' ' '; echo
  umount small; fi
$R compare $D/sample --out k --no-figures --fixes-per-hour 12 --threads 1 > /dev/null 2>&1
for d in 0.5 1.5; do timeout -s KILL $d $R compare $D/sample --out k --no-figures --fixes-per-hour 12 --threads 1 >/dev/null 2>&1; echo "killed after $d s: left $(ls -d k.tmp.* k.old.* 2>/dev/null | tr '\n' ' ')"; done
timeout -s TERM 1 $R compare $D/sample --out k --no-figures --fixes-per-hour 12 --threads 1 >/dev/null 2>&1; echo "TERM after 1 s: rc $? left $(ls -d k.tmp.* k.old.* 2>/dev/null | tr '\n' ' ')"
row "rerun after kills" $R compare $D/sample --out k --no-figures --fixes-per-hour 12 --threads 1; ls -d k.tmp.* k.old.* 2>/dev/null
# batch: the same option rules
printf '[[deployment]]\npath = "%s"\n' $D/sample/d01/t1/deployment.toml > bstudy.toml
for a in "--threads -2" "--threads 1e3" "--fixes-per-hour nan" "--epoch-s nan" "--speed-model -1,-5" "--shard 3/2" "--shard x" "--cross-validate -1" "--method kalman"; do row "batch $a" $R batch bstudy.toml $a --out bo; done
[ -e bo ] && echo "  (bo exists!)"
