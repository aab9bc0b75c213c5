#!/usr/bin/python3
"""The perceptual frame metric as a researcher writes it in numpy (DESIGN.md, "Frame metric"),
for the kernel's throughput to be measured against.

    tests/bench/numpy_metric.py A.bvh B.bvh METRIC.json [--csv OUT] [--rows N]

Reads the two BVH files (clips at the metric's rate: no resampling here), computes forward
kinematics, the floor alignment of every frame pair from window sums, and the three terms with F,
row by row of A, each row vectorized over B's frames and points. Prints frame pairs per second.
Supports what bench_numpy.sh uses: every point weighted by the term's "*" weight, one measure.
"""
import argparse
import json
import math
import sys
import time

import numpy as np


def read_bvh(path):
    tokens = open(path).read().split()
    pos = 0
    names, parents, offsets, channels, end_site = [], [], [], [], []
    stack = []

    def take():
        nonlocal pos
        pos += 1
        return tokens[pos - 1]

    while True:
        word = take()
        if word in ("ROOT", "JOINT"):
            names.append(take())
            parents.append(stack[-1] if stack else -1)
            end_site.append(False)
            channels.append([])
        elif word == "End":
            take()  # "Site"
            names.append(names[stack[-1]] + "_EndSite")
            parents.append(stack[-1])
            end_site.append(True)
            channels.append([])
        elif word == "{":
            stack.append(len(names) - 1)
        elif word == "}":
            stack.pop()
        elif word == "OFFSET":
            offsets.append([float(take()) for _ in range(3)])
        elif word == "CHANNELS":
            channels[-1] = [take() for _ in range(int(take()))]
        elif word == "MOTION":
            break
    take()  # Frames:
    frames = int(take())
    take(), take()  # Frame Time:
    frame_time = float(take())
    width = sum(len(c) for c in channels)
    values = np.array(tokens[pos:pos + frames * width], dtype=float).reshape(frames, width)
    return dict(names=names, parents=parents, offsets=np.array(offsets), channels=channels,
                end_site=end_site, values=values, frame_time=frame_time)


def qmul(a, b):
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], -1)


def qrotate(q, v):
    u = q[..., 1:]
    t = 2 * np.cross(u, v)
    return v + q[..., :1] * t + np.cross(u, t)


def forward_kinematics(bvh):
    """World positions (frames x points x 3), local and world rotations (frames x points x 4)."""
    frames = bvh["values"].shape[0]
    count = len(bvh["names"])
    local = np.zeros((frames, count, 4))
    local[..., 0] = 1
    translation = np.broadcast_to(bvh["offsets"], (frames, count, 3)).copy()
    column = 0
    axes = {"X": 1, "Y": 2, "Z": 3}
    for k, names in enumerate(bvh["channels"]):
        q = local[:, k]
        for name in names:
            v = bvh["values"][:, column]
            column += 1
            if name.endswith("position"):
                translation[:, k, "XYZ".index(name[0])] = v
            else:
                half = np.radians(v) / 2
                r = np.zeros((frames, 4))
                r[:, 0] = np.cos(half)
                r[:, axes[name[0]]] = np.sin(half)
                q = qmul(q, r)  # channels apply in the order listed (intrinsic)
        local[:, k] = q
    world = np.zeros_like(local)
    position = np.zeros((frames, count, 3))
    for k, parent in enumerate(bvh["parents"]):
        if parent < 0:
            world[:, k], position[:, k] = local[:, k], translation[:, k]
        else:
            world[:, k] = qmul(world[:, parent], local[:, k])
            position[:, k] = position[:, parent] + qrotate(world[:, parent], translation[:, k])
    return position, local, world


def pelvis_of(bvh, local):
    """The topmost joint with more than one child joint or a moving rotation."""
    k = 0
    while True:
        children = [c for c, p in enumerate(bvh["parents"]) if p == k and not bvh["end_site"][c]]
        moving = np.abs(np.abs(np.sum(local[:, k] * local[0, k], -1)) - 1).max() > 1e-12
        if len(children) != 1 or moving:
            return k
        k = children[0]


def below(bvh, k, pelvis):
    while k >= 0 and k != pelvis:
        k = bvh["parents"][k]
    return k == pelvis


def features(path, metric):
    bvh = read_bvh(path)
    position, local, world = forward_kinematics(bvh)
    pelvis = pelvis_of(bvh, local)
    points = [k for k in range(len(bvh["names"])) if below(bvh, k, pelvis)]
    joints = [k for k in points if not bvh["end_site"][k] and k != pelvis]
    chain = np.zeros(len(bvh["names"]))
    for k in points:
        if k != pelvis:
            chain[k] = chain[bvh["parents"][k]] + np.linalg.norm(bvh["offsets"][k])
    unit = metric.get("length_unit", "auto")
    unit = chain.max() if unit == "auto" else unit
    p = position[:, points] / unit
    dt = bvh["frame_time"]
    v = np.empty_like(p)
    v[1:-1] = (p[2:] - p[:-2]) / (2 * dt)
    v[0], v[-1] = (p[1] - p[0]) / dt, (p[-1] - p[-2]) / dt
    fps = 1 / dt
    return dict(p=p, v=v, q=local[:, joints], pelvis=world[:, pelvis], fps=fps,
                h=int(math.floor(metric["window_seconds"] * fps / 2 + 1e-9)))


def measure(spec):
    kind = spec["kind"]
    if kind == "square":
        return np.square
    if kind == "abs":
        return np.abs
    if kind == "sigmoid":
        s, c = spec["s"], spec["c"]
        return lambda x: 1 / (1 + np.exp(-s * (x - c)))
    n = spec["n"]
    return lambda x: np.abs(x) ** n


def window_sum(per_pair, h):
    """sum over t = -h..h of per_pair[i+t, j+t] where both frames exist."""
    na, nb = per_pair.shape
    padded = np.zeros((na + 2 * h, nb + 2 * h))
    padded[h:h + na, h:h + nb] = per_pair
    return sum(padded[h + t:h + t + na, h + t:h + t + nb] for t in range(-h, h + 1))


def alignment(a, b, h):
    """theta, x0, z0 for every frame pair: the closed-form fit of B's window cloud onto A's."""
    xa, za, xb, zb = a["p"][..., 0], a["p"][..., 2], b["p"][..., 0], b["p"][..., 2]
    na, nb = len(xa), len(xb)
    dot = window_sum(xa @ xb.T + za @ zb.T, h)
    cross = window_sum(xa @ zb.T - za @ xb.T, h)
    points = xa.shape[1]

    def padded(values, n):
        out = np.zeros(n + 2 * h)
        out[h:h + n] = values
        return out

    ones_a, ones_b = padded(np.ones(na), na), padded(np.ones(nb), nb)
    sums = {}
    for name, values, side in (("X", xa.sum(1), "a"), ("Z", za.sum(1), "a"), ("Xb", xb.sum(1), "b"),
                               ("Zb", zb.sum(1), "b"), ("n", None, None)):
        total = np.zeros((na, nb))
        for t in range(-h, h + 1):
            sa = ones_a[h + t:h + t + na]
            sb = ones_b[h + t:h + t + nb]
            if side == "a":
                sa = padded(values, na)[h + t:h + t + na]
            elif side == "b":
                sb = padded(values, nb)[h + t:h + t + nb]
            total += np.outer(sa, sb)
        sums[name] = total
    X, Z, Xb, Zb = sums["X"], sums["Z"], sums["Xb"], sums["Zb"]
    W = sums["n"] * points
    theta = np.arctan2(cross - (X * Zb - Xb * Z) / W, dot - (X * Xb + Z * Zb) / W)
    c, s = np.cos(theta), np.sin(theta)
    return theta, (X - Xb * c - Zb * s) / W, (Z + Xb * s - Zb * c) / W


def score_matrix(a, b, metric, rows=None):
    F = measure(metric["measure"])
    terms = metric["terms"]
    weight = {name: terms[name]["coefficient"] * terms[name]["weights"]["*"] if name in terms else 0
              for name in ("angles", "positions", "velocities")}
    theta, x0, z0 = alignment(a, b, a["h"])
    na = len(a["p"]) if rows is None else rows
    scores = np.empty((na, len(b["p"])))
    for i in range(na):
        c, s = np.cos(theta[i])[:, None], np.sin(theta[i])[:, None]
        bx, by, bz = b["p"][..., 0], b["p"][..., 1], b["p"][..., 2]
        moved = np.stack([bx * c + bz * s + x0[i][:, None], by, -bx * s + bz * c + z0[i][:, None]], -1)
        positions = F(np.linalg.norm(a["p"][i] - moved, axis=-1)).sum(1)
        vx, vy, vz = b["v"][..., 0], b["v"][..., 1], b["v"][..., 2]
        turned = np.stack([vx * c + vz * s, vy, -vx * s + vz * c], -1)
        velocities = F(np.linalg.norm(a["v"][i] - turned, axis=-1)).sum(1)
        local = np.abs(np.einsum("jk,njk->nj", a["q"][i], b["q"]))
        yaw = np.zeros((len(theta[i]), 4))
        yaw[:, 0], yaw[:, 2] = np.cos(theta[i] / 2), np.sin(theta[i] / 2)
        pelvis = np.abs(qmul(yaw, b["pelvis"]) @ a["pelvis"][i])
        angles = F(2 * np.arccos(np.minimum(1, local))).sum(1) + F(2 * np.arccos(np.minimum(1, pelvis)))
        scores[i] = (weight["angles"] * angles + weight["positions"] * positions +
                     weight["velocities"] * velocities)
    return scores


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("metric")
    parser.add_argument("--csv", help="write the scores, a line per frame of A")
    parser.add_argument("--rows", type=int, help="score only A's first ROWS frames")
    args = parser.parse_args()
    metric = json.load(open(args.metric))
    started = time.perf_counter()
    a, b = features(args.a, metric), features(args.b, metric)
    if any(abs(clip["fps"] / metric["fps"] - 1) > 1e-3 for clip in (a, b)):
        sys.exit("numpy_metric.py: the clips must be at the metric's rate (no resampling here)")
    scores = score_matrix(a, b, metric, args.rows)
    seconds = time.perf_counter() - started
    print(f"numpy: {scores.size} frame pairs in {seconds:.2f} s: {scores.size / seconds:.3g} pairs/s")
    if args.csv:
        np.savetxt(args.csv, scores, delimiter=",", fmt="%.9g")


if __name__ == "__main__":
    main()
