#!/usr/bin/env bash
# Installs the dependencies, builds the toolkit and runs the demo: a motion graph built from
# generated walk clips, and a walk synthesized from it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMOTION_BUILD_TESTS=OFF -DMOTION_PYTHON=ON >/dev/null
cmake --build build -j "$(nproc)"
# The library, graphbuild and the Python module installed into ./install (no root needed).
cmake --install build --prefix install >/dev/null
site=$(cmake -L -N build | sed -n 's/^MOTION_PYTHON_INSTALL_DIR:STRING=//p')

demo=demo-output
rm -rf "$demo"
mkdir -p "$demo"
graphbuild=build/graphbuild/graphbuild
build/examples/make_walks "$demo/clips" >/dev/null
"$graphbuild" build "$demo/clips" --out "$demo/graph.json" --dot "$demo/graph.dot" --heatmaps "$demo/heatmaps"
"$graphbuild" inspect "$demo/graph.json"
"$graphbuild" synth "$demo/graph.json" --seconds 20 --seed 1 --out "$demo/walk.bvh" --log "$demo/walk.log.json"
"$graphbuild" evaluate "$demo/walk.bvh" --log "$demo/walk.log.json" --reference "$demo/clips"
"$graphbuild" info "$demo/walk.bvh"
# The same walk as glTF 2.0, for Blender, game engines and three.js, and a page that plays it
# beside two of its clips.
"$graphbuild" export "$demo/walk.bvh" --out "$demo/walk.glb"
"$graphbuild" view "$demo/walk.bvh" "$demo/clips/walk_normal.bvh" "$demo/clips/walk_brisk.bvh" --graph "$demo/graph.json" \
    --log "$demo/walk.log.json" --out "$demo/view"
# A walk that follows a path: 2 m ahead, a turn to the left (toward +X), 2 m along +X.
printf '{"points": [[0, 0], [0, 200], [100, 370], [300, 470], [500, 470]]}\n' > "$demo/path.json"
"$graphbuild" path "$demo/graph.json" --path "$demo/path.json" --out "$demo/path.bvh" --log "$demo/path.log.json"
# The same from Python, with the installed module.
PYTHONPATH="install/$site" /usr/bin/python3 examples/python/walkthrough.py "$demo/clips" "$demo/python"
echo
echo "demo output in $(pwd)/$demo:"
echo "  clips/       five generated walk clips (BVH)"
echo "  graph.json   the motion graph (docs/graph-format.md)"
echo "  graph.dot    the same for Graphviz (dot -Tsvg graph.dot > graph.svg)"
echo "  heatmaps/    the frame-pair scores of each clip pair: the threshold, candidates and kept transitions marked"
echo "  walk.bvh     20 s synthesized by walking the graph (plays in Blender or three.js)"
echo "  walk.log.json  what the walk played, segment by segment"
echo "  walk.glb     the same walk as glTF 2.0 (docs/formats.md): drag it into Blender or https://gltf-viewer.donmccurdy.com"
echo "  view/        the walk beside two of its clips, its log and the graph: open $(pwd)/$demo/view/index.html in a browser"
echo "  path.json    a path on the floor (docs/path.md), from (0, 0) to (500, 470) cm"
echo "  path.bvh     a walk that follows it (the line above says where it ended); path.log.json, its log"
echo "  python/      the same steps from Python (examples/python/walkthrough.py): a graph, a walk, scores.png"
echo
echo "Python: PYTHONPATH=$(pwd)/install/$site python3 -c 'import motiongraph' (docs/python.md)"
