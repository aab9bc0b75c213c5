#!/usr/bin/python3
"""How well `graphbuild fit` recovers simulated participants of different kinds, for each objective.

    tests/bench/fit_participants.py [BUILD_DIR] [--starts N] [--rounds N] [--noise F ...]

For each participant (a hidden metric in examples/), noise level (a fraction of the spread of the
hidden clip distances) and objective: 1500 trials of 4 of the 21 walks are designed and simulated,
`graphbuild fit --measure all` fits them, and the fitted metric's clip distances (computed afresh
with `graphbuild distances`) are ranked against the hidden ones (Spearman over the 210 pairs),
side by side with the raw vote table's ranking. Prints a Markdown table.
"""
import argparse
import csv
import json
import os
import subprocess
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
WALKS = os.path.join(ROOT, "..", "shared", "data", "walk_styles", "bandai_namco_2")
PARTICIPANTS = {
    "docs' (sigmoid, arms and spine angles, hands and head positions)": "hidden_participant_metric.json",
    "sigmoid on leg positions": "participant_leg_positions.json",
    "abs on upper-body angles, plus velocities": "participant_upper_body.json",
}


def table_csv(path):
    rows = list(csv.reader(open(path)))
    names = rows[0][1:]
    values = np.array([[float(x) if x else np.nan for x in row[1:]] for row in rows[1:]])
    return names, values


def spearman(x, y):
    rx, ry = (np.argsort(np.argsort(v, kind="stable"), kind="stable").astype(float) for v in (x, y))
    for r, v in ((rx, x), (ry, y)):  # ties share their mean rank
        for value in np.unique(v):
            tied = v == value
            r[tied] = r[tied].mean()
    return float(np.corrcoef(rx, ry)[0, 1])


def upper(m):
    return m[np.triu_indices(len(m), 1)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", nargs="?", default="build-tests")
    parser.add_argument("--starts", type=int, default=200)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--noise", type=float, nargs="+", default=[0.05, 0.1])
    parser.add_argument("--objectives", nargs="+", default=["votes", "table"])
    parser.add_argument("--participants", nargs="+", type=int, help="which of the three (1-3); default all")
    args = parser.parse_args()
    graphbuild = os.path.join(ROOT, args.build, "graphbuild", "graphbuild")
    walks = sorted(os.path.join(WALKS, f) for f in os.listdir(WALKS) if f.endswith(".bvh"))
    run = lambda *command: subprocess.run([graphbuild, *command], check=True, capture_output=True, text=True)
    print("| participant | noise | objective | fitted Spearman | votes' table Spearman | held-out log-lik. per trial"
          " | best measure | fit time |")
    print("|---|---:|---|---:|---:|---:|---|---:|")
    with tempfile.TemporaryDirectory() as out:
        plan = os.path.join(out, "plan.json")
        run("design", "--clips", *walks, "--trials", "1500", "--seed", "1", "--out", plan)
        for number, (label, metric) in enumerate(PARTICIPANTS.items(), 1):
            if args.participants and number not in args.participants:
                continue
            metric = os.path.join(ROOT, "examples", metric)
            hidden_csv = os.path.join(out, "hidden.csv")
            run("distances", *walks, "--metric", metric, "--csv", hidden_csv)
            names, hidden = table_csv(hidden_csv)
            spread = float(upper(hidden).max() - upper(hidden).min())
            for noise in args.noise:
                votes, table = os.path.join(out, "votes.json"), os.path.join(out, "table.csv")
                for path in (votes, table):
                    if os.path.exists(path):
                        os.remove(path)
                run("simulate", "--metric", metric, "--plan", plan, "--clips", *walks, "--noise",
                    str(noise * spread), "--seed", "2", "--out", votes)
                run("table", votes, "--csv", table)
                table_names, raw = table_csv(table)
                assert table_names == names
                raw_rank = spearman(upper(raw), upper(hidden))
                for objective in args.objectives:
                    fitted, report, fitted_csv = (os.path.join(out, f) for f in
                                                  ("fitted.json", "report.json", "fitted.csv"))
                    for path in (fitted, report, fitted_csv):
                        if os.path.exists(path):
                            os.remove(path)
                    started = time.perf_counter()
                    run("fit", "--clips", *walks, "--votes", votes, "--measure", "all", "--starts",
                        str(args.starts), "--rounds", str(args.rounds), "--objective", objective,
                        "--seed", "1", "--out", fitted, "--report", report)
                    seconds = time.perf_counter() - started
                    run("distances", *walks, "--metric", fitted, "--csv", fitted_csv)
                    _, recovered = table_csv(fitted_csv)
                    fits = json.load(open(report))["fits"]
                    chosen = json.load(open(fitted))["measure"]["kind"]  # graphbuild's choice (choose_fit)
                    best = next(f for f in fits if f["measure"] == chosen)
                    print(f"| {label} | {noise:.0%} | {objective} | {spearman(upper(recovered), upper(hidden)):.3f}"
                          f" | {raw_rank:.3f} | {best['cv_log_likelihood']:.3f} | {best['measure']} | {seconds:.0f} s |",
                          flush=True)


if __name__ == "__main__":
    main()
