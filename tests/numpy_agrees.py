#!/usr/bin/python3
"""The kernel against an independent formulation: tests/bench/numpy_metric.py, the metric as a
researcher writes it in numpy (its own BVH reader and kinematics), scores the first 40 rows of CMU
131_02 x 131_03 like `graphbuild matrix` does, for each measure, within 1e-4 (relative, for scores
above 1; it agrees to about 1e-6).

    numpy_agrees.py GRAPHBUILD DATA_DIR
"""
import copy
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "bench"))
import numpy_metric  # noqa: E402

graphbuild, data = sys.argv[1:3]
a, b = (os.path.join(data, "cmu", name) for name in ("131_02.bvh", "131_03.bvh"))
base = json.load(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "bench", "cmu_sigmoid_metric.json")))
rows = 40
failed = False
with tempfile.TemporaryDirectory() as work:
    for measure in ({"kind": "square"}, {"kind": "abs"}, {"kind": "sigmoid", "s": 10.0, "c": 0.2},
                    {"kind": "power", "n": 0.7}):
        metric = copy.deepcopy(base)
        metric["measure"] = measure
        metric_path, csv = os.path.join(work, "metric.json"), os.path.join(work, "scores.csv")
        with open(metric_path, "w") as out:
            json.dump(metric, out)
        if os.path.exists(csv):
            os.remove(csv)
        subprocess.run([graphbuild, "matrix", a, b, "--metric", metric_path, "--csv", csv], check=True)
        fast = np.loadtxt(csv, delimiter=",", max_rows=rows)
        reference = numpy_metric.score_matrix(numpy_metric.features(a, metric), numpy_metric.features(b, metric),
                                              metric, rows)
        if fast.shape != reference.shape:
            print(f"{measure['kind']}: graphbuild gave {fast.shape} scores, numpy {reference.shape} FAILED")
            failed = True
            continue
        error = float((np.abs(fast - reference) / np.maximum(1, np.abs(reference))).max())
        ok = error <= 1e-4
        failed |= not ok
        print(f"{measure['kind']}: {fast.size} frame pairs, largest difference {error:.2e} {'ok' if ok else 'FAILED'}")
sys.exit(1 if failed else 0)
