"""The Python module against the command line on the shared data: the same clips, scores, periods,
distances and graphs; numpy shapes and dtypes; errors as exceptions; the GIL released while scoring.
Run by ctest (python.pytest) with PYTHONPATH at the built module, MOTION_DATA_DIR and GRAPHBUILD."""

import csv
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import motiongraph as mg

DATA = Path(os.environ["MOTION_DATA_DIR"])
GRAPHBUILD = os.environ["GRAPHBUILD"]
WALKS = DATA / "walk_styles" / "bandai_namco_2"
LOCOMOTION = DATA / "locomotion" / "bandai_namco_2_normal"
CMU = DATA / "cmu" / "131_02.bvh"


def graphbuild_json(*args):
    return json.loads(subprocess.run([GRAPHBUILD, *map(str, args)], check=True, capture_output=True, text=True).stdout)


def walks(count):
    return sorted(WALKS.glob("*.bvh"))[:count]


def test_clips_hold_the_skeleton_and_the_channels_as_arrays():
    clip = mg.load_bvh(CMU)
    assert (clip.name, clip.frames, len(clip.joints)) == ("131_02", 1247, 38)
    assert clip.fps == pytest.approx(120, rel=1e-4)
    assert repr(clip) == f"<Clip '131_02': 1247 frames at {clip.fps:.6g} fps, 38 points>"
    assert clip.rotations.shape == (1247, 38, 4) and clip.rotations.dtype == np.float64
    assert clip.translations.shape == (1247, 38, 3)
    assert clip.offsets.shape == (38, 3)
    assert np.allclose(np.linalg.norm(clip.rotations, axis=2), 1)
    assert all(parent < k for k, parent in enumerate(clip.parents))
    assert clip.parents[0] == -1
    # The same text parsed, and written and read back.
    assert np.array_equal(mg.parse_bvh(CMU.read_text(), "again").rotations, clip.rotations)


def test_a_clip_written_back_reads_the_same(tmp_path):
    clip = mg.load_bvh(walks(1)[0])
    turned = clip.rotations
    turned[:, 1] = [0, np.sin(0.25), 0, np.cos(0.25)]  # the hips turned half a radian about y
    clip.rotations = turned
    mg.save_bvh(clip, tmp_path / "turned.bvh")
    back = mg.load_bvh(tmp_path / "turned.bvh")
    # q and -q are one rotation; BVH keeps angles to a millionth of a degree.
    same = np.minimum(np.abs(back.rotations - clip.rotations).max(axis=2),
                      np.abs(back.rotations + clip.rotations).max(axis=2))
    assert same.max() < 1e-6
    assert np.allclose(back.translations, clip.translations, atol=1e-5)
    with pytest.raises(ValueError, match="rotations must be frames x points x 4"):
        clip.rotations = turned[:, :, :3]
    # What a BVH file cannot hold is refused whole, naming the frame and point.
    before = clip.rotations
    for bad in (np.nan, np.inf):
        broken = before.copy()
        broken[3, 2, 1] = bad
        with pytest.raises(ValueError, match=r"rotations\[3, 2\] must be a quaternion of finite numbers"):
            clip.rotations = broken
    broken = before.copy()
    broken[5, 0] = 0
    with pytest.raises(ValueError, match=r"rotations\[5, 0\] must be a quaternion of finite numbers, not all 0"):
        clip.rotations = broken
    assert np.array_equal(clip.rotations, before)
    moved = clip.translations
    moved[7, 1, 2] = np.nan
    with pytest.raises(ValueError, match=r"translations\[7, 1\] must be finite"):
        clip.translations = moved
    assert np.isfinite(clip.translations).all()


def test_forward_kinematics_is_graphbuild_fk():
    clip = mg.load_bvh(walks(1)[0])
    world = mg.forward_kinematics(clip)
    assert world.positions.shape == (clip.frames, len(clip.joints), 3)
    assert world.rotations.shape == (clip.frames, len(clip.joints), 4)
    assert world.velocities.shape == world.positions.shape
    fk = graphbuild_json("fk", walks(1)[0], "--stride", 7)
    assert fk["joints"] == clip.joints
    assert np.allclose(world.positions[fk["frame_indices"]], np.array(fk["frames"]), atol=1e-9)
    # Velocities are central differences of the positions.
    middle = (world.positions[2] - world.positions[0]) / (2 * clip.frame_time)
    assert np.allclose(world.velocities[1], middle)


def test_score_matrix_is_graphbuild_matrix(tmp_path):
    a, b = walks(2)
    for args, clips in (((a,), (a,)), ((a, b), (a, b))):
        out = tmp_path / "scores.csv"
        subprocess.run([GRAPHBUILD, "matrix", *map(str, args), "--csv", str(out)], check=True)
        expected = np.array([[float(v) for v in row] for row in csv.reader(out.open())])
        scores = mg.score_matrix(*[mg.load_bvh(c) for c in clips], threads=2)
        assert scores.dtype == np.float32 and scores.flags["C_CONTIGUOUS"]
        assert scores.shape == expected.shape
        assert np.allclose(scores, expected, rtol=1e-6, atol=1e-7)  # the CSV has 9 digits


def test_score_matrix_lets_other_threads_run():
    """While one thread scores, another runs Python: it could not if the GIL were held.

    The switch interval is made huge, so that a thread holding the GIL keeps it until it gives it
    up: the other thread then runs during the call only if score_matrix gives it up."""
    clip = mg.load_bvh(CMU)
    at_120 = json.loads(mg.Metric.default().to_json())
    at_120["fps"] = 120  # CMU's own rate: a call of some 50 ms, against the 2000 turns' 1 ms
    metric = mg.Metric.parse(json.dumps(at_120))
    started, span, ticks = threading.Event(), {}, []

    def score():
        started.set()
        span["start"] = time.perf_counter()
        mg.score_matrix(clip, metric=metric, threads=1)
        span["end"] = time.perf_counter()

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1000)
    try:
        worker = threading.Thread(target=score)
        worker.start()
        started.wait()
        for _ in range(2000):
            ticks.append(time.perf_counter())
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    during = [t for t in ticks if span["start"] < t < span["end"]]
    assert len(during) >= len(ticks) // 2, f"{len(during)} of {len(ticks)} turns of the other thread ran during the scoring"


def test_metric_reads_writes_and_reports_errors(tmp_path):
    default = mg.Metric.default()
    again = mg.Metric.parse(default.to_json())
    assert again.to_json() == default.to_json()
    path = tmp_path / "metric.json"
    path.write_text('{\n  "fps": "fast"\n}\n')
    with pytest.raises(mg.InputError) as error:
        mg.Metric.load(path)
    assert error.value.file == str(path)
    assert "fps" in error.value.message
    assert isinstance(error.value, ValueError)


def test_files_are_read_in_order_on_several_threads_and_the_first_bad_one_is_named(tmp_path):
    files = walks(6)
    clips = mg.load_bvh_files(files, threads=2)
    assert [c.source for c in clips] == [str(f) for f in files]
    for clip, file in zip(clips, files):
        alone = mg.load_bvh(file)
        assert np.array_equal(clip.rotations, alone.rotations)
        assert np.array_equal(clip.translations, alone.translations)
    bad = tmp_path / "bad.bvh"
    bad.write_text(files[0].read_text() + " 1\n")
    with pytest.raises(mg.InputError) as error:
        mg.load_bvh_files([files[1], bad, tmp_path / "missing.bvh"], threads=3)
    assert error.value.file == str(bad)
    assert "more frame lines than Frames: says" in error.value.message


def test_a_bad_bvh_names_its_line_and_column():
    with pytest.raises(mg.InputError) as error:
        mg.parse_bvh("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n", "truncated.bvh")
    assert (error.value.file, error.value.line, error.value.column) == ("truncated.bvh", 5, 1)
    assert str(error.value).startswith("truncated.bvh:5:1: ")


def test_periods_comparisons_and_distances_are_the_command_lines():
    files = walks(4)
    clips = [mg.load_bvh(f) for f in files]
    period = mg.find_period(clips[0])
    expected = graphbuild_json("period", files[0], "--json")
    assert (period.period_frames, period.start_frame) == (expected["period_frames"], expected["start_frame"])
    assert period.clarity == pytest.approx(expected["clarity"])
    compared = mg.compare_clips(clips[0], clips[3])
    expected = graphbuild_json("compare", files[0], files[3], "--json")
    assert compared["distance"] == pytest.approx(expected["distance"])
    assert compared["curve"].tolist() == expected["curve"]
    table = mg.clip_distances(clips, threads=2)
    expected = graphbuild_json("distances", *files, "--json")
    assert np.allclose(table, np.array(expected["distances"]))
    assert np.array_equal(table, table.T) and not table.diagonal().any()


def test_a_graph_built_in_python_is_graphbuild_builds(tmp_path):
    files = sorted(LOCOMOTION.glob("*walk_normal*.bvh"))[:4]
    clips = [mg.load_bvh(f) for f in files]
    graph = mg.build_graph(clips, blend_seconds=0.3, threads=2)
    assert graph.clips == [c.name for c in clips]
    built = tmp_path / "graph.json"
    subprocess.run([GRAPHBUILD, "build", *map(str, files), "--out", str(built), "--quiet"], check=True)
    expected = json.loads(built.read_text())
    ours = json.loads(graph.to_json())
    assert ours["transitions"] == expected["transitions"]
    assert ours["nodes"] == expected["nodes"]
    assert len(graph.nodes) == len(expected["nodes"]) and len(graph.edges) == len(expected["edges"])
    # The search alone finds the builder's candidates (its defaults are the builder's).
    found = mg.find_transitions(clips, threads=2)
    assert [(c.from_clip, c.from_frame, c.to_clip, c.to_frame) for c in found] == \
        [(c.from_clip, c.from_frame, c.to_clip, c.to_frame) for c in graph.candidates]
    with pytest.raises(mg.SettingsError, match="rule"):
        mg.find_transitions(clips, rule="lowest")
    # Every transition the builder kept that is not a bridge is one of the candidates.
    candidates = {(c.from_clip, c.from_frame, c.to_clip, c.to_frame) for c in graph.candidates}
    kept = [(t["from_clip"], t["from_frame"], t["to_clip"], t["to_frame"]) for t in graph.transitions if not t["bridge"]]
    assert kept and set(kept) <= candidates
    assert graph.coverage_percent > 50
    with pytest.raises(TypeError, match="unexpected keyword argument 'blend_second'"):
        mg.build_graph(clips, blend_second=0.3)
    with pytest.raises(TypeError, match=r"^build_graph\(\): blend_seconds must be float, not str$"):
        mg.build_graph(clips, blend_seconds="long")
    with pytest.raises(TypeError, match=r"^build_graph\(\): cap_per_pair must be a number or None, not str$"):
        mg.build_graph(clips, cap_per_pair="3")
    assert mg.build_graph(clips, blend_seconds=0.9).settings.bridge_blend_seconds == 0.9
    settings = mg.GraphBuildSettings()
    settings.blend_seconds = 0.4
    assert repr(settings).startswith("<GraphBuildSettings rule='relative', relative_threshold=1.0, ")
    assert "blend_seconds=0.4, " in repr(settings) and repr(settings).endswith(", threads=0>")
    with pytest.raises(mg.SettingsError) as error:
        mg.build_graph(clips, blend_seconds=-1)
    assert error.value.field == "blend_seconds"


def test_synthesized_walks_are_synths(tmp_path):
    files = sorted(LOCOMOTION.glob("*walk_normal*.bvh"))[:4]
    clips = [mg.load_bvh(f) for f in files]
    graph = mg.build_graph(clips)
    walk = mg.synthesize(graph, clips, seconds=6, seed=3)
    assert walk.motion.frames == 180
    assert np.array_equal(walk.motion.rotations, mg.synthesize(graph, clips, seconds=6, seed=3).motion.rotations)
    log = json.loads(walk.log(graph))
    assert log["frames"] == 180 and log["segments"]
    # The same walk from the saved graph, its clips read from their sources, as `graphbuild synth`.
    path = tmp_path / "graph.json"
    graph.save(path)
    again = mg.synthesize(mg.load_graph(path), seconds=6, seed=3, graph_path=path)
    assert np.array_equal(again.motion.rotations, walk.motion.rotations)
    subprocess.run([GRAPHBUILD, "synth", str(path), "--seconds", "6", "--seed", "3", "--out", str(tmp_path / "w.bvh")],
                   check=True)
    synth = mg.forward_kinematics(mg.load_bvh(tmp_path / "w.bvh")).positions
    assert np.allclose(synth, mg.forward_kinematics(walk.motion).positions, atol=1e-3)  # BVH's 6 decimals
    with pytest.raises(ValueError, match="the graph has 4 clips, 1 were given"):
        mg.synthesize(graph, clips[:1])


def test_fitting_finds_a_metric_for_simulated_votes(tmp_path):
    files = walks(6)
    plan, votes = tmp_path / "plan.json", tmp_path / "votes.json"
    subprocess.run([GRAPHBUILD, "design", "--clips", *map(str, files), "--trials", "40", "--out", str(plan)], check=True)
    hidden = Path(__file__).resolve().parents[2] / "examples" / "hidden_participant_metric.json"
    subprocess.run([GRAPHBUILD, "simulate", "--metric", str(hidden), "--plan", str(plan), "--clips", *map(str, files),
                    "--out", str(votes)], check=True)
    loaded = mg.load_votes(votes)
    assert loaded.trials == 40 and len(loaded.clips) == 6
    table = mg.distance_table(loaded)
    assert table.shape == (6, 6)
    clips = [mg.load_bvh(f) for f in files]
    result = mg.fit(clips, loaded, measure="abs", rounds=1, starts=8, folds=0, threads=2)
    assert result.measure == "abs"
    assert result.loss < np.log(6)  # better than picking pairs at random
    assert json.loads(result.metric.to_json())["measure"]["kind"] == "abs"
    with pytest.raises(mg.InputError, match="names clip"):
        mg.fit(clips[1:], loaded, starts=2, rounds=1, folds=0)
    with pytest.raises(mg.SettingsError):
        mg.fit(clips, loaded, measure="cube")
