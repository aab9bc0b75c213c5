#!/usr/bin/env bash
# Benchmark of the research pipeline on the 21 walks of Bandai Namco dataset 2: the distance
# table, and a fit of all four measures with 1000 starts each to a simulated participant's votes
# (the walk-through of docs/fitting.md). Prints wall times and peak memory.
# With OUT_DIR, the plan, votes, fitted metric and report stay there. With BASELINE (another
# build's graphbuild), its fit runs too, on the same votes, for the figures side by side.
#   tests/bench/bench_fit.sh [BUILD_DIR] [OUT_DIR] [BASELINE]
set -euo pipefail
cd "$(dirname "$0")/../.."
graphbuild=${1:-build-tests}/graphbuild/graphbuild
walks=(../shared/data/walk_styles/bandai_namco_2/*.bvh)
if [ -n "${2:-}" ]; then
    out=$2
    mkdir -p "$out"
else
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
fi
measure() {  # label, command...: runs it, then prints its wall time and peak memory
    local label=$1
    shift
    local start=$SECONDS
    if [ -x /usr/bin/time ]; then
        /usr/bin/time -f "$label: %e s wall, %M KiB peak" "$@" >/dev/null 2>"$out/time.txt"
        tail -1 "$out/time.txt"
    else
        "$@" >/dev/null 2>&1
        echo "$label: $((SECONDS - start)) s wall"
    fi
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
"$graphbuild" design --clips "${walks[@]}" --trials 3000 --seed 1 --out "$out/plan.json"
"$graphbuild" simulate --metric examples/hidden_participant_metric.json --plan "$out/plan.json" --clips "${walks[@]}" \
    --noise 0.05 --seed 2 --out "$out/votes.json"
measure "distances (21 walks)" "$graphbuild" distances "${walks[@]}" --csv "$out/distances.csv"
if [ -n "${3:-}" ]; then
    measure "baseline $3: fit (all measures, 1000 starts each)" "$3" fit --clips "${walks[@]}" \
        --votes "$out/votes.json" --measure all --starts 1000 --seed 1 --out "$out/baseline_fitted.json"
fi
measure "fit (all measures, 1000 starts each)" "$graphbuild" fit --clips "${walks[@]}" --votes "$out/votes.json" \
    --measure all --starts 1000 --seed 1 --out "$out/fitted.json" --report "$out/report.json"
