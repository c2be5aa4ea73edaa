#!/usr/bin/env bash
# Draws the module map of docs/architecture.md from CMake's own view of the targets: `cmake --graphviz` on a scratch
# configure, keeping reckon's libraries, the `reckon` executable and their external dependencies (tests,
# benchmarks and fuzzers left out), then Graphviz's `dot` for the picture (Debian: graphviz) if it is installed.
#   scripts/module_map.sh            writes docs/architecture/modules.dot (and modules.png)
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/architecture
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cat > "$scratch/CMakeGraphVizOptions.cmake" <<'OPTIONS'
set(GRAPHVIZ_GRAPH_NAME "reckon modules")
# Tests, benchmarks and fuzzers, and what the external packages link in turn, are left out.
set(GRAPHVIZ_IGNORE_TARGETS "_tests$" "^bench_" "^fuzz_" "^GTest::" "^benchmark::" "^gmock" "^/" "^-l" "^dl$" "^gflags$"
    "^glog::")
set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)
set(GRAPHVIZ_GENERATE_DEPENDERS FALSE)
OPTIONS
cmake -S . -B "$scratch" --graphviz="$scratch/modules.dot" > /dev/null
mkdir -p "$out"
# The legend CMake adds is the same in every graph: the map keeps only the nodes and edges, in CMake's order.
awk '/^subgraph clusterLegend/{skip=1} !skip{print} skip&&/^}/{skip=0}' "$scratch/modules.dot" > "$out/modules.dot"
if command -v dot > /dev/null; then
  dot -Tpng -Grankdir=BT -Gdpi=80 "$out/modules.dot" -o "$out/modules.png"
  echo "wrote $out/modules.dot and $out/modules.png"
else
  echo "wrote $out/modules.dot (install graphviz for $out/modules.png)"
fi
