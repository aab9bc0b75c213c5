#!/usr/bin/python3
"""The picture of docs/path.md: each path and the pelvis of the walk that followed it, from above.
Needs Debian's python3-matplotlib; run by hand.

usage: tests/bench/path_pictures.py GRAPHBUILD OUT.png NAME=PATH.json,WALK.bvh ...
"""
import json
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

graphbuild, out = sys.argv[1:3]
runs = [arg.split("=", 1) for arg in sys.argv[3:]]
fig, axes = plt.subplots(1, len(runs), figsize=(4.2 * len(runs), 4.4))
axes = [axes] if len(runs) == 1 else axes
for ax, (name, files) in zip(axes, runs):
    path_file, walk_file = files.split(",")
    points = json.load(open(path_file))["points"]
    fk = json.loads(subprocess.check_output([graphbuild, "fk", walk_file]))
    pelvis = next(k for k, parent in enumerate(fk["parents"]) if parent >= 0 and fk["joints"][k] in ("Hips", "hips"))
    ax.plot([p[0] for p in points], [p[1] for p in points], color="grey", lw=3, alpha=0.5, label="path")
    ax.plot([f[pelvis][0] for f in fk["frames"]], [f[pelvis][2] for f in fk["frames"]], color="#c44e52", lw=1,
            label="pelvis")
    ax.plot(points[0][0], points[0][1], "o", color="black", ms=4)
    ax.set_title(name, fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("z (cm)")
    ax.legend(fontsize=8, loc="best")
fig.tight_layout()
fig.savefig(out, dpi=80)
