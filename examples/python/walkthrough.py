"""From a folder of BVH clips to a heatmap, a motion graph and a walk, in Python (docs/python.md).

    python3 examples/python/walkthrough.py CLIPS_FOLDER OUTPUT_FOLDER

With matplotlib installed (Debian's python3-matplotlib) it also draws the first two clips' scores.
"""

import json
import sys
import time
from pathlib import Path

import numpy as np

import motiongraph as mg

clips_folder, out = Path(sys.argv[1]), Path(sys.argv[2])
out.mkdir(parents=True, exist_ok=True)

# The walks of the folder (at most eight, to stay quick).
files = sorted(f for f in clips_folder.glob("*.bvh") if "walk" in f.name)[:8]
clips = [mg.load_bvh(f) for f in files]
print(f"{len(clips)} clips, {sum(c.frames for c in clips)} frames; the first: {clips[0]}")

# Every frame pair of two clips, as a numpy array.
start = time.perf_counter()
scores = mg.score_matrix(clips[0], clips[1])
seconds = time.perf_counter() - start
print(f"scores {scores.shape}, {scores.size / seconds:.3g} frame pairs per second; least {scores.min():.3f}")

try:
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6, 5))
    shown = axes.imshow(np.log10(np.maximum(scores, np.percentile(scores[scores > 0], 1))), cmap="viridis")
    axes.set_xlabel(f"{clips[1].name}: frame (30 fps)")
    axes.set_ylabel(f"{clips[0].name}: frame (30 fps)")
    figure.colorbar(shown, label="log10 score")
    figure.savefig(out / "scores.png", dpi=100)
    print(f"heatmap: {out / 'scores.png'}")
except ImportError:
    print("matplotlib is not installed: no heatmap")

# A graph, saved as graphbuild writes it, and a 10 s walk through it.
graph = mg.build_graph(clips, blend_seconds=0.3)
graph.save(out / "graph.json")
print(f"{graph}: coverage {graph.coverage_percent:.1f} %")
walk = mg.synthesize(graph, clips, seconds=10, seed=1)
mg.save_bvh(walk.motion, out / "walk.bvh")
(out / "walk.log.json").write_text(walk.log(graph))
segments = json.loads(walk.log(graph))["segments"]
print(f"walk: {walk.motion.frames} frames in {len(segments)} segments -> {out / 'walk.bvh'}")
