#!/usr/bin/env bash
# Installs the dependencies, builds the toolkit and runs the demo on generated walk clips.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMOTION_BUILD_TESTS=OFF >/dev/null
cmake --build build -j "$(nproc)"

demo=demo-output
rm -rf "$demo"
mkdir -p "$demo"
build/examples/make_walks "$demo/clips" >/dev/null
build/graphbuild/graphbuild info --json "$demo"/clips/*.bvh >"$demo/clips.json"
build/graphbuild/graphbuild fk "$demo/clips/walk_normal.bvh" --stride 10 --out "$demo/walk_normal_fk.json"
echo
echo "demo output in $(pwd)/$demo:"
echo "  clips/            generated walk clips (BVH)"
echo "  clips.json        graphbuild info --json on them"
echo "  walk_normal_fk.json  world positions of walk_normal, every 10th frame"
