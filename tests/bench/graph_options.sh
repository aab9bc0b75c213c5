#!/usr/bin/env bash
# The measured table of docs/graph.md: what `graphbuild build` keeps of the 68 locomotion clips
# and the 21 walk styles under its defaults and a few other options.
#   tests/bench/graph_options.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build-tests}
graphbuild=$build/graphbuild/graphbuild
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
echo
echo "| set | options | clips kept | runs kept | frames in clip edges | transitions per clip | median clip edge (frames) | bridges | transition cost p90 | build | JSON |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
row() {
    local set=$1 data=$2
    shift 2
    local start end
    start=$(date +%s.%N)
    if ! "$graphbuild" build "$data" "$@" --quiet --out "$out/graph.json" 2>"$out/error"; then
        echo "| $set | \`${*:-defaults}\` | fails: $(cut -c1-80 "$out/error") |||||||||"
        return
    fi
    end=$(date +%s.%N)
    "$graphbuild" inspect "$out/graph.json" --json >"$out/summary.json"
    python3 - "$set" "${*:-defaults}" "$out/summary.json" "$(echo "$end - $start" | bc)" "$(du -h "$out/graph.json" | cut -f1)" <<'PY'
import json, sys
name, options, path, seconds, size = sys.argv[1:6]
s = json.load(open(path))
runs = [c for c in s["per_clip"] if "run_" in c["name"]]
kept_runs = sum(1 for c in runs if c["frames_in_graph"] > 0)
print(f"| {name} | `{options}` | {s['clips_in_graph']} of {s['clips']} | "
      f"{f'{kept_runs} of {len(runs)}' if runs else '-'} | {100 * s['frames_in_graph'] / s['frames']:.1f} % | "
      f"{s['transitions_per_clip']:.1f} | {s['clip_edge_frames']['median']:.0f} | {s['bridges']} | "
      f"{s['transition_costs']['p90']:.3g} | {float(seconds):.1f} s | {size} |")
PY
}
loco=../shared/data/locomotion/bandai_namco_2_normal
styles=../shared/data/walk_styles/bandai_namco_2
for set in loco styles; do
    data=${!set}
    row "$set" "$data"
    row "$set" "$data" --spacing 0.25
    row "$set" "$data" --spacing 0.5
    row "$set" "$data" --relative 0.5
    row "$set" "$data" --relative 2
    row "$set" "$data" --bridge-blend-seconds 1
    row "$set" "$data" --no-bridges
    row "$set" "$data" --no-bridges --islands 1
    row "$set" "$data" --spacing 0
    row "$set" "$data" --percentile 1 --spacing 0 --no-bridges
done
