#!/usr/bin/env bash
# `graphbuild build` against the numpy formulation of the same metric (tests/bench/numpy_metric.py),
# in one run: CMU 131_02 x 131_03 (120 fps, 38 points, sigmoid, a 0.31 s window). Prints each one's
# frame pairs per second, whole process (reading the BVH files included), and their ratio.
#   tests/bench/bench_numpy.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
graphbuild=${1:-build}/graphbuild/graphbuild
metric=tests/bench/cmu_sigmoid_metric.json
a=../shared/data/cmu/131_02.bvh
b=../shared/data/cmu/131_03.bvh
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
start=$(date +%s.%N)
"$graphbuild" build "$a" "$b" --metric "$metric" --out "$out/graph.json" 2>"$out/build.txt"
end=$(date +%s.%N)
# The builder's summary says how many frame pairs it scored (each clip with itself too).
pairs=$(grep -oE '[0-9.e+]+ frame pairs scored' "$out/build.txt" | cut -d' ' -f1)
seconds=$(python3 -c "print(f'{$end - $start:.2f}')")
build_rate=$(python3 -c "print(f'{$pairs / $seconds:.3g}')")
echo "graphbuild build: $pairs frame pairs in $seconds s: $build_rate pairs/s"
numpy_line=$(/usr/bin/python3 tests/bench/numpy_metric.py "$a" "$b" "$metric")
echo "$numpy_line"
numpy_rate=$(sed -E 's/.*: ([0-9.e+]+) pairs\/s/\1/' <<<"$numpy_line")
echo "ratio: $(python3 -c "print(f'{$build_rate / $numpy_rate:.0f}')") x"
