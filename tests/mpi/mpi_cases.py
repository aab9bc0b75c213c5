#!/usr/bin/env python3
"""graphbuild build and distances under real mpirun (OpenMPI): the same bytes as one process for
1, 2 and 3 ranks, and failing ranks that end the job with a clear error, no hang, no output.

usage: mpi_cases.py CASE GRAPHBUILD MPIRUN DATA_DIR WORK_DIR
CASE: build | distances | faults
"""
import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

CASE, GRAPHBUILD, MPIRUN, DATA, WORK = sys.argv[1:6]
DATA = Path(DATA)
WORK = Path(WORK) / CASE
shutil.rmtree(WORK, ignore_errors=True)
WORK.mkdir(parents=True)

# mpirun refuses root unless told; oversubscribe: 3 ranks on 2 cores.
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
LIMIT = 300  # seconds: a hang fails the test instead of holding up ctest

LOCOMOTION = DATA / "locomotion" / "bandai_namco_2_normal"
# Runs and walks: several clips of two kinds, small enough for 3 ranks on 2 cores.
CLIPS = [str(LOCOMOTION / f"dataset-2_{name}.bvh") for name in (
    "run_normal_001", "run_normal_002", "run_normal_003", "walk_normal_004", "walk_normal_005",
    "walk_normal_006", "walk-turn-left_normal_001", "walk-turn-right_normal_001")]
WALKS = sorted(str(p) for p in (DATA / "walk_styles" / "bandai_namco_2").glob("*.bvh"))

failures = []


def check(ok, what):
    print(("ok:   " if ok else "FAIL: ") + what)
    if not ok:
        failures.append(what)


def run(args, ranks=None, mpmd=None):
    """graphbuild ARGS alone (ranks None), under mpirun -n RANKS, or as an MPMD job of (ranks,
    argv) parts; returns the completed process."""
    if mpmd:
        command = [MPIRUN]
        for k, (n, argv) in enumerate(mpmd):
            command += ([":"] if k else []) + ["-n", str(n)] + argv
    elif ranks:
        command = [MPIRUN, "-n", str(ranks), GRAPHBUILD] + args
    else:
        command = [GRAPHBUILD] + args
    try:
        return subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=LIMIT)
    except subprocess.TimeoutExpired:
        check(False, f"{' '.join(command)} finished within {LIMIT} s")
        raise SystemExit(1)


def digest(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def same_bytes(name, args, outputs, stdout=False):
    """Runs ARGS alone and under 1, 2 and 3 ranks; every output (and stdout) must be the same bytes."""
    results = {}
    for ranks in (None, 1, 2, 3):
        tag = "alone" if ranks is None else f"n{ranks}"
        files = {o: str(WORK / f"{name}_{tag}{Path(o).suffix}") for o in outputs}
        argv = [a if a not in files else files[a] for a in args]
        # One thread per rank, two for the process alone: what is dealt out differs every time.
        p = run(argv + ["--threads", "2" if ranks is None else "1"], ranks)
        check(p.returncode == 0, f"{name} {tag}: exit 0 (got {p.returncode}: {p.stderr.strip()[-400:]})")
        results[tag] = [digest(f) for f in files.values()] + ([p.stdout] if stdout else [])
        if ranks and ranks > 1:
            check("rank 1" not in p.stderr and p.stderr.count("coverage") <= 1,
                  f"{name} {tag}: only rank 0 prints")
    for tag in ("n1", "n2", "n3"):
        check(results[tag] == results["alone"], f"{name}: {tag} gives the same bytes as one process")


if CASE == "build":
    same_bytes("relative", ["build", *CLIPS, "--out", "graph.json", "--dot", "graph.dot"],
               ["graph.json", "graph.dot"])
    # The percentile rule merges every rank's histogram of scores.
    same_bytes("percentile", ["build", *CLIPS, "--percentile", "3", "--radius", "2", "--out", "graph.json"],
               ["graph.json"])
    # A graph with many pairs of one clip (the tiles of one pair split between ranks).
    same_bytes("cmu", ["build", str(DATA / "cmu" / "131_02.bvh"), str(DATA / "cmu" / "131_03.bvh"),
                       "--out", "graph.json"], ["graph.json"])
elif CASE == "distances":
    same_bytes("distances", ["distances", *WALKS, "--csv", "table.csv"], ["table.csv"])
    same_bytes("distances_json", ["distances", *WALKS[:5], "--json"], [], stdout=True)
elif CASE == "faults":
    out = WORK / "graph.json"
    graph = [GRAPHBUILD, "build", "--quiet", "--out", str(out), "--threads", "1"]

    def ends_cleanly(what, p, status, message):
        """STATUS None: any failure (a rank out of memory may also crash inside MPI once it has told)."""
        if status is None:
            check(p.returncode != 0, f"{what}: non-zero exit (got {p.returncode}; {p.stderr.strip()[-600:]})")
        else:
            check(p.returncode == status, f"{what}: exit {status} (got {p.returncode}; {p.stderr.strip()[-600:]})")
        check(message in p.stderr, f"{what}: stderr says {message!r}")
        check(not out.exists() and not list(WORK.glob("*.tmp*")), f"{what}: no output file, no temporary")

    missing = str(WORK / "missing.bvh")
    ends_cleanly("a file missing on rank 1",
                 run(None, mpmd=[(1, graph + CLIPS[:3]), (1, graph + CLIPS[:2] + [missing])]),
                 1, f"graphbuild: error: rank 1: {missing}: cannot open file")
    ends_cleanly("a file missing on every rank", run(["build", *CLIPS[:2], missing, "--out", str(out)], 3),
                 1, f"graphbuild: error: every rank: {missing}: cannot open file")
    ends_cleanly("another clip on rank 2",
                 run(None, mpmd=[(2, graph + CLIPS[:3]), (1, graph + CLIPS[:2] + [CLIPS[4]])]),
                 1, "graphbuild: error: rank 2: the clips, metric or settings differ from rank 0's")
    ends_cleanly("other settings on rank 1",
                 run(None, mpmd=[(1, graph + CLIPS[:3]), (1, graph + CLIPS[:3] + ["--radius", "2"])]),
                 1, "graphbuild: error: rank 1: the clips, metric or settings differ from rank 0's")
    ends_cleanly("a bad option on every rank", run(["build", *CLIPS[:2], "--radius", "0", "--out", str(out)], 2),
                 2, "graphbuild: error: --radius: must be in [1, 1000], got 0")
    # Out of memory on one rank: 80 MB of address space holds MPI and the clips, not the scoring.
    # Exit 1 as a rule; on some machines the starved rank's MPI then crashes (exit 139) as the job
    # ends, after the error is out, and its banner may come between rank 0's words.
    everything = [str(LOCOMOTION)]
    ends_cleanly("rank 1 out of memory",
                 run(None, mpmd=[(1, graph + everything),
                                 (1, ["sh", "-c", 'ulimit -v 80000; exec "$0" "$@"'] + graph + everything)]),
                 None, "rank 1: out of memory")
    # A rank killed while the others score (one second of processor time, then SIGKILL). Power F,
    # the slowest measure, at 60 fps (four times the pairs), so that each rank's share takes about
    # eight seconds (the default metric's takes under one).
    slow = WORK / "power_metric.json"
    slow.write_text('{"fps": 60, "measure": {"kind": "power", "n": 0.3}}')
    slow_graph = graph + everything + ["--metric", str(slow)]
    p = run(None, mpmd=[(1, slow_graph), (1, ["sh", "-c", 'ulimit -t 1; exec "$0" "$@"'] + slow_graph)])
    check(p.returncode != 0, f"a rank killed: non-zero exit (got {p.returncode})")
    check("rank 1" in p.stderr and "signal 9" in p.stderr, "a rank killed: mpirun names the rank and the signal")
    check(not out.exists(), "a rank killed: no output file")
    # Distances: a clip without a period on one rank's share.
    no_period = str(DATA / "walk_styles" / "bandai_namco_1" / "dataset-1_walk_normal_002.bvh")
    table = WORK / "table.csv"
    p = run(["distances", *WALKS[:3], no_period, "--csv", str(table), "--threads", "1"], 2)
    check(p.returncode == 1, f"distances, a clip with no period: exit 1 (got {p.returncode})")
    check("graphbuild: error: rank 1: dataset-1_walk_normal_002: no period" in p.stderr,
          "distances, a clip with no period: the rank and the clip named")
    check(not table.exists(), "distances: no table written")
else:
    raise SystemExit(f"unknown case {CASE}")

print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
