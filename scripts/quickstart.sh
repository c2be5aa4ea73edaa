#!/usr/bin/env bash
# The README's first command: installs what is missing, builds reckon, and runs the main job on the sample study in
# data/sample, writing Table 1, the fix-rate sweep, figures, tracks and a run record to out/sample.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)"
build/apps/reckon compare data/sample/study.toml --out out/sample
