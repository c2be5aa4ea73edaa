#!/usr/bin/env bash
# The real fur seal (data/fixtures/furseal-trackreconstruction) with DCDR and the smoother side by side: both
# tracks through all six Fastloc fixes inside the sensor window, and the cross-validation score of each at the
# held-out fixes (every 2nd, corrected with the rest). Writes docs/figures/furseal_tracks.png and prints the scores.
#   scripts/furseal_figure.sh [OUT_DIR]   (default out/furseal; needs a built reckon and gnuplot)
set -euo pipefail
cd "$(dirname "$0")/.."
O=${1:-out/furseal}
R=build/apps/reckon
T=data/fixtures/furseal-trackreconstruction/deployment.toml
mkdir -p "$O" docs/figures
for m in gps dcdr smoother; do
  $R run "$T" --method "$m" --speed-model 1.5,0.5 --cross-validate 2 --out "$O/$m" > "$O/$m.txt"
  grep "cross-validation" "$O/$m.txt" | sed "s/^ */$m: /"
done
# The fixes inside the sensor window are GPS alone's track points; the first and last bound the tracks.
t0=$(awk -F, 'NR==2{print $2}' "$O/gps/track.csv")
t1=$(awk -F, 'END{print $2}' "$O/gps/track.csv")
for m in dcdr smoother; do
  awk -F, -v a="$t0" -v b="$t1" 'NR>1 && $2>=a && $2<=b {print $5/1000, $6/1000}' "$O/$m/track.csv" > "$O/$m.dat"
done
awk -F, 'NR>1 {print $5/1000, $6/1000}' "$O/gps/track.csv" > "$O/fixes.dat"
gnuplot <<GP
set terminal pngcairo size 1000,420 font ",11"
set output "docs/figures/furseal_tracks.png"
set title "Northern fur seal (TrackReconstruction, July 2009): 2.3 h, six Fastloc fixes"
set xlabel "east (km)"; set ylabel "north (km)"; set size ratio -1; set grid; set key bottom left
plot "$O/dcdr.dat" w l lw 2 lc rgb "#d95f02" t "DCDR (the paper)", \
     "$O/smoother.dat" w l lw 2 lc rgb "#1b9e77" t "smoother", \
     "$O/fixes.dat" w p pt 7 ps 1.5 lc rgb "black" t "Fastloc fixes"
GP
echo "wrote docs/figures/furseal_tracks.png"
