#!/usr/bin/env bash
# Benchmark of `graphbuild build` on the 68 Bandai Namco locomotion clips: prints the builder's
# own summary (pairs per second, transitions found and kept, wall time, peak memory).
#   tests/bench/bench_build.sh [BUILD_DIR] [extra build options...]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build-tests}
shift || true
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
"$build/graphbuild/graphbuild" build ../shared/data/locomotion/bandai_namco_2_normal --out "$out/graph.json" "$@" 2>&1 | tail -1
echo "graph JSON: $(du -h "$out/graph.json" | cut -f1)"
