#!/usr/bin/env bash
# Wall time of `graphbuild build` on the 68 Bandai Namco locomotion clips, alone and under mpirun
# with 1 and 2 ranks, side by side in one run (best of 3 each), and whether every graph is the
# same bytes. Needs a build with -DMOTION_MPI=ON (docs/cluster.md).
#   tests/bench/bench_mpi.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build-tests}
graphbuild=$(realpath "$build/graphbuild/graphbuild")
clips=$(realpath ../shared/data/locomotion/bandai_namco_2_normal)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(mpirun --version | head -1)"
printf '%-34s %10s %12s %s\n' "run" "wall s" "build s" "graph"
first=""
run() {  # NAME COMMAND...: best wall time of three, the builder's own time, the graph's digest
    local name=$1 best="" inner="" t0 t1 wall
    shift
    for _ in 1 2 3; do
        t0=$(date +%s.%N)
        "$@" --out "$out/graph.json" 2> "$out/err"
        t1=$(date +%s.%N)
        wall=$(awk "BEGIN { print $t1 - $t0 }")
        if [ -z "$best" ] || awk "BEGIN { exit !($wall < $best) }"; then
            best=$wall
            inner=$(grep -o '[0-9.]* s, peak' "$out/err" | cut -d' ' -f1)
        fi
    done
    local digest
    digest=$(sha256sum "$out/graph.json" | cut -c1-12)
    [ -n "$first" ] || first=$digest
    printf '%-34s %10.2f %12s %s%s\n' "$name" "$best" "$inner" "$digest" "$([ "$digest" = "$first" ] || echo ' DIFFERS')"
}
run "alone, 1 thread" "$graphbuild" build "$clips" --threads 1
run "alone, 2 threads" "$graphbuild" build "$clips" --threads 2
# mpirun binds each rank to one core by default: a rank's threads then share it.
run "mpirun -n 1, 2 threads, bound" mpirun -n 1 "$graphbuild" build "$clips" --threads 2
run "mpirun -n 1, 2 threads, unbound" mpirun -n 1 --bind-to none "$graphbuild" build "$clips" --threads 2
run "mpirun -n 2, 1 thread each" mpirun -n 2 "$graphbuild" build "$clips" --threads 1
run "mpirun -n 2, 2 threads each" mpirun -n 2 --bind-to none "$graphbuild" build "$clips" --threads 2
first=""  # not the same clips: its own graph
run "mpirun -n 2, one clip: the startup" mpirun -n 2 "$graphbuild" build "$clips/dataset-2_run_normal_001.bvh" --threads 1
