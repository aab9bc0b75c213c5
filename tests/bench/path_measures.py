#!/usr/bin/python3
"""The measured tables and the picture of docs/path.md: writes the three paths of the targets (a
3 m radius circle, a 20 m S-curve of two opposite arcs, a straight 10 m line with a 90 degree corner
in the middle), follows each with `graphbuild path`, reaches goals 15 m away in eight directions,
prints markdown tables and draws each path with the pelvis of its walk from above.
Needs Debian's python3-matplotlib; run by hand.

usage: tests/bench/path_measures.py GRAPHBUILD GRAPH.json OUT_DIR [PATH OPTIONS...]
"""
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

graphbuild, graph, out_dir = sys.argv[1:4]
options = sys.argv[4:]
os.makedirs(out_dir, exist_ok=True)


def s_curve(radius=500.0, angle=2.0, pieces=40):
    """An arc of radius * angle turning one way, then one as long turning the other."""
    points = []
    for k in range(pieces + 1):
        a = angle * k / pieces
        points.append([radius - radius * math.cos(a), radius * math.sin(a)])
    x, z = points[-1]
    centre = [x - radius * math.cos(angle), z + radius * math.sin(angle)]
    for k in range(1, pieces + 1):
        a = angle - angle * k / pieces
        points.append([centre[0] + radius * math.cos(a), centre[1] - radius * math.sin(a)])
    return points


paths = {
    "circle": [[300 * math.sin(2 * math.pi * k / 64), 300 - 300 * math.cos(2 * math.pi * k / 64)] for k in range(65)],
    "s_curve": s_curve(),
    "corner": [[0, 0], [0, 500], [500, 500]],
}


def run(args):
    return json.loads(subprocess.check_output([graphbuild, "path", graph, *args, "--json", *options]))


print("| path | length | motion | mean distance | largest | at the end | searches | edges expanded | search time | per second of motion |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
walks = {}
for name, points in paths.items():
    path_file = os.path.join(out_dir, name + ".json")
    walks[name] = os.path.join(out_dir, name + ".bvh")
    with open(path_file, "w") as f:
        json.dump({"points": points}, f)
    r = run(["--path", path_file, "--out", walks[name], "--log", os.path.join(out_dir, name + ".log.json")])
    length = sum(math.dist(a, b) for a, b in zip(points, points[1:]))
    print(f"| {name} | {length / 100:.1f} m | {r['seconds']:.1f} s | {r['mean_distance']:.1f} cm | "
          f"{r['largest_distance']:.1f} cm | {r['end_distance']:.1f} cm | {r['searches']} | {r['expansions']} | "
          f"{r['search_seconds']:.2f} s | {1000 * r['search_seconds'] / r['seconds']:.0f} ms |")

print()
print("| path | frames that are blends | toe drift per footstep, median | p90 | largest acceleration | hitches per minute |")
print("|---|---:|---:|---:|---:|---:|")
for name in paths:
    m = json.loads(subprocess.check_output([graphbuild, "evaluate", walks[name], "--log",
                                            os.path.join(out_dir, name + ".log.json"), "--json"]))["measures"]
    print(f"| {name} | {100 * m['blended_share']:.0f} % | {m['drift_median']:.2f} cm | {m['drift_p90']:.2f} cm | "
          f"{m['largest_acceleration']:.2f} cm/frame² | {m['hitches_per_minute']:.1f} |")

print()
print("| goal 15 m away at | motion | at the end | search time |")
print("|---|---:|---:|---:|")
for degrees in range(0, 360, 45):
    a = math.radians(degrees)
    goal = f"{1500 * math.sin(a):.3f},{1500 * math.cos(a):.3f}"
    r = run([f"--goal={goal}", "--out", os.path.join(out_dir, "goal.bvh")])
    print(f"| {degrees} degrees | {r['seconds']:.1f} s | {r['end_distance']:.1f} cm | {r['search_seconds']:.2f} s |")

fig, axes = plt.subplots(1, len(paths), figsize=(4.2 * len(paths), 4.4))
for ax, (name, points) in zip(axes, paths.items()):
    fk = json.loads(subprocess.check_output([graphbuild, "fk", walks[name]]))
    pelvis = next(k for k, parent in enumerate(fk["parents"]) if parent >= 0 and fk["joints"][k] in ("Hips", "hips"))
    ax.plot([p[0] for p in points], [p[1] for p in points], color="grey", lw=3, alpha=0.5, label="path")
    ax.plot([f[pelvis][0] for f in fk["frames"]], [f[pelvis][2] for f in fk["frames"]], color="#c44e52", lw=1,
            label="pelvis")
    ax.plot(points[0][0], points[0][1], "o", color="black", ms=4)
    ax.set_title(name, fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("z (cm)")
    ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(os.path.join(out_dir, "paths.png"), dpi=110)
