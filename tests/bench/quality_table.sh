#!/usr/bin/env bash
# The measured table of docs/quality.md: 60 s walks synthesized from the default graph of the 68
# locomotion clips, three seeds, each way of playing them, measured by graphbuild evaluate against
# the source clips. Writes the walks, logs and measures into OUT_DIR for quality_pictures.py.
#   tests/bench/quality_table.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build-tests}
out=${2:-/tmp/motion-quality}
graphbuild=$build/graphbuild/graphbuild
clips=$(cd ../shared/data/locomotion/bandai_namco_2_normal && pwd)
mkdir -p "$out"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
"$graphbuild" build "$clips" --quiet --out "$out/graph.json"
"$graphbuild" evaluate "$clips/dataset-2_walk_normal_004.bvh" --reference "$clips" --json --details > "$out/reference.json"
echo
echo "| playing | seed | frames that are blends | toe drift per footstep, median (cm) | p90 (cm) | largest acceleration (cm/frame^2) | hitches per minute |"
echo "|---|---:|---:|---:|---:|---:|---:|"
python3 - "$out/reference.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["reference"]
print(f"| source clips (all 68) | | | {r['drift_median']:.2f} | {r['drift_p90']:.2f} | {r['largest_acceleration']:.2f} | {r['hitches_per_minute']:.1f} |")
PY
run() {
    local label=$1 name=$2
    shift 2
    for seed in 1 2 3; do
        "$graphbuild" synth "$out/graph.json" --seconds 60 --seed "$seed" "$@" --out "$out/$name-$seed.bvh" \
            --log "$out/$name-$seed.log.json"
        "$graphbuild" evaluate "$out/$name-$seed.bvh" --log "$out/$name-$seed.log.json" --json --details \
            > "$out/$name-$seed.json"
        python3 - "$label" "$seed" "$out/$name-$seed.json" <<'PY'
import json, sys
label, seed, path = sys.argv[1:4]
m = json.load(open(path))["measures"]
print(f"| {label} | {seed} | {100 * m['blended_share']:.1f} % | {m['drift_median']:.2f} | {m['drift_p90']:.2f} | "
      f"{m['largest_acceleration']:.2f} | {m['hitches_per_minute']:.1f} |")
PY
    done
}
run "blends by their own time" warp --no-foot-lock --min-clip-seconds 0
run "+ at least 1 s in a clip" stay --no-foot-lock
run "+ feet locked (defaults)" default
