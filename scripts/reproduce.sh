#!/usr/bin/env bash
# Reruns every table and figure in docs/results.md from nothing but this repository: simulates the default study
# (and its variants), runs `reckon compare` on each, and runs the benchmarks. Outputs go to out/results/; each
# run writes run.json (version, options, seed, input checksums) beside its outputs. About 2 minutes on 2 cores once
# built, plus 5-10 minutes for the reporting panel (bench_seed_panel, docs/protocol.md).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" > /dev/null
R=build/apps/reckon
O=out/results
rm -rf "$O" && mkdir -p "$O"

echo "== The paper's study: default simulated study (9 dogs x 3-8 trials, seed 1), every method, every rate"
$R simulate --study --seed 1 --out "$O/study" > "$O/simulate.txt"
$R compare "$O/study" --out "$O/paper" | tee "$O/paper.txt"

echo "== Robustness: 5 % of the fixes displaced by 50-500 m outliers"
$R compare "$O/study" --out "$O/outliers" --fixes-per-hour 12 --outlier-fraction 0.05 --no-figures | tee "$O/outliers.txt"

echo "== A collar that turns 30 degrees on the neck halfway through every trial"
$R simulate --study --seed 1 --collar-turn-deg 30 --out "$O/study-turn" > /dev/null
$R compare "$O/study-turn" --out "$O/turn" --fixes-per-hour 12 --no-figures | tee "$O/turn.txt"

echo "== The real fur seal: DCDR and the smoother at held-out fixes (docs/figures/furseal_tracks.png)"
scripts/furseal_figure.sh "$O/furseal" | tee "$O/furseal.txt"

echo "== Benchmarks (bench_seed_panel: the reporting panel, docs/protocol.md)"
for b in parse_csv simulate baselines smoother compare_study hand_held_walks seed_panel; do
  echo "-- bench_$b"
  build/bench/bench_$b | tee "$O/bench_$b.txt"
done
