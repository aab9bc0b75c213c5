#!/usr/bin/python3
"""The pictures of docs/quality.md, from what tests/bench/quality_table.sh wrote (and, for the
walk before this work, OUT_DIR/before-1.json measured the same way). Needs Debian's
python3-matplotlib; run by hand, not by the tests.

usage: tests/bench/quality_pictures.py OUT_DIR DOCS_IMAGE_DIR
"""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out, images = map(pathlib.Path, sys.argv[1:3])
images.mkdir(parents=True, exist_ok=True)
graph = json.load(open(out / "graph.json"))
reference = json.load(open(out / "reference.json"))["reference"]


def kind(name):
    return "run" if "run_" in name else "turn" if "turn" in name else "walk"


colours = {"walk": "#4c72b0", "turn": "#55a868", "run": "#dd8452", "blend": "#c44e52", "bridge": "#8c1c13"}

# A strip per walk: what plays at each frame, and the largest acceleration beside the sources'.
walks = [("before: the old graph and blends, seed 2 (no log: what played is not known)", "before-2", False),
         ("after: defaults, seed 2 (seed 1 runs the whole minute)", "default-2", True)]
walks = [w for w in walks if (out / (w[1] + ".json")).exists()]
fig, axes = plt.subplots(2 * len(walks), 1, figsize=(12, 2.6 * len(walks)), sharex=True,
                         gridspec_kw={"height_ratios": [1, 3] * len(walks)})
for n, (title, name, logged) in enumerate(walks):
    strip, curve = axes[2 * n], axes[2 * n + 1]
    measures = json.load(open(out / (name + ".json")))["measures"]
    if logged:
        log = json.load(open(out / (name + ".log.json")))
        for s in log["segments"]:
            begin, end = s["output"]
            if s["kind"] == "clip":
                colour = colours[kind(s["clip_name"])]
            else:
                colour = colours["bridge" if s["bridge"] else "blend"]
            strip.axvspan(begin, end, color=colour, lw=0)
    strip.set_yticks([])
    strip.set_title(title, loc="left", fontsize=10)
    curve.plot(measures["accelerations"], lw=0.6, color="black", label="largest acceleration of any point")
    curve.axhline(reference["largest_acceleration"], color="grey", ls="--", lw=1,
                  label="largest in the 68 source clips")
    for k, h in enumerate(measures["hitch_frames"]):
        curve.axvline(h, color="red", lw=0.8, label="hitch" if k == 0 else None)
    curve.set_ylabel("cm / frame²")
    curve.legend(loc="upper right", fontsize=8)
axes[-1].set_xlabel("frame (30 fps)")
handles = [matplotlib.patches.Patch(color=c, label=k) for k, c in colours.items()]
fig.legend(handles=handles, loc="lower center", ncol=5, fontsize=8, frameon=False)
fig.tight_layout(rect=(0, 0.04, 1, 1))
fig.savefig(images / "quality_strip.png", dpi=80)

# Footstep drift: the sources', before and after.
fig, ax = plt.subplots(figsize=(7, 3.4))
series = [("source clips", reference["footstep_drifts"])]
for label, name in (("before", "before"), ("after (defaults)", "default")):
    drifts = []
    for seed in (1, 2, 3):
        path = out / f"{name}-{seed}.json"
        if path.exists():
            drifts += json.load(open(path))["measures"]["footstep_drifts"]
    if drifts:
        series.append((label, drifts))
bins = [x * 0.25 for x in range(0, 25)]
for label, drifts in series:
    ax.hist([min(d, 5.99) for d in drifts], bins=bins, histtype="step", lw=1.5, density=True, label=f"{label} ({len(drifts)})")
ax.set_xlabel("toe drift per footstep (cm; the last bin holds all beyond)")
ax.set_ylabel("share of footsteps")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(images / "footstep_drift.png", dpi=80)
