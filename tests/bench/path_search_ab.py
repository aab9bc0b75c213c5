#!/usr/bin/python3
"""Search time of `graphbuild path` for builds side by side, in one run: the three paths of
docs/path.md (written by path_measures.py into its OUT_DIR), each build in turn, ROUNDS rounds,
medians printed. Builds that search the same way expand the same edges; the first is the baseline.

usage: tests/bench/path_search_ab.py GRAPH.json PATHS_DIR ROUNDS NAME=GRAPHBUILD [NAME=GRAPHBUILD...]
"""
import json
import statistics
import subprocess
import sys
import tempfile

graph, paths_dir, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
builds = dict(arg.split("=", 1) for arg in sys.argv[4:])
paths = ["circle", "s_curve", "corner"]
runs = {name: {p: [] for p in paths} for name in builds}
with tempfile.TemporaryDirectory() as out:
    for _ in range(rounds):
        for name, exe in builds.items():
            for p in paths:
                r = json.loads(subprocess.check_output(
                    [exe, "path", graph, "--path", f"{paths_dir}/{p}.json", "--out", f"{out}/walk.bvh", "--json"]))
                runs[name][p].append(r)
print("| build | " + " | ".join(f"{p}: search, per second of motion, edges" for p in paths) + " |")
print("|---|" + "---:|" * len(paths))
baseline = next(iter(builds))
for name in builds:
    cells = []
    for p in paths:
        seconds = statistics.median(r["search_seconds"] for r in runs[name][p])
        base = statistics.median(r["search_seconds"] for r in runs[baseline][p])
        r = runs[name][p][0]
        cells.append(f"{seconds:.3f} s, {1000 * seconds / r['seconds']:.0f} ms, {r['expansions']} "
                     f"(x{base / seconds:.2f})")
    print(f"| {name} | " + " | ".join(cells) + " |")
