"""motiongraph.score_matrix from Python against the numpy formulation of the same metric
(numpy_metric.py), in one run, on the same clips: CMU 131_02 x 131_03 at their 120 fps, sigmoid,
38 points (cmu_sigmoid_metric.json). Each from the files to the score matrix; best of three.

    PYTHONPATH=BUILD/python /usr/bin/python3 tests/bench/bench_python.py [THREADS]
"""

import json
import os
import sys
import time
from pathlib import Path

import numpy as np

import motiongraph as mg

here = Path(__file__).resolve().parent
sys.path.insert(0, str(here))
import numpy_metric  # noqa: E402

data = here.parents[2] / "shared" / "data" / "cmu"
a_path, b_path = data / "131_02.bvh", data / "131_03.bvh"
metric_path = here / "cmu_sigmoid_metric.json"
threads = int(sys.argv[1]) if len(sys.argv) > 1 else 0


def best_of(runs, work):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        result = work()
        times.append(time.perf_counter() - start)
    return min(times), result


def ours():
    metric = mg.Metric.load(metric_path)
    return mg.score_matrix(mg.load_bvh(a_path), mg.load_bvh(b_path), metric=metric, threads=threads)


def theirs():
    metric = json.load(open(metric_path))
    return numpy_metric.score_matrix(numpy_metric.features(str(a_path), metric),
                                     numpy_metric.features(str(b_path), metric), metric)


print(f"machine: {os.cpu_count()} cores; motiongraph.score_matrix threads={threads} (0: all)")
seconds, scores = best_of(3, ours)
print(f"motiongraph.score_matrix: {scores.size} frame pairs in {seconds:.3f} s: {scores.size / seconds:.3g} pairs/s")
numpy_seconds, expected = best_of(3, theirs)
print(f"numpy formulation:        {expected.size} frame pairs in {numpy_seconds:.3f} s: "
      f"{expected.size / numpy_seconds:.3g} pairs/s")
print(f"ratio: {numpy_seconds / seconds:.0f} x; largest relative difference "
      f"{np.max(np.abs(scores - expected) / np.maximum(np.abs(expected), 1e-6)):.2g}")
