"""The simulator and the mapper from Python: the same figures as `strata run`, and keyframes fed one by one."""
import numpy as np
import pytest

import strata
from conftest import run_cli

# What varies from run to run however the map is made: time and memory.
# The loop closer's backlog too: how far its worker thread is behind depends on the machine's load (the map does not).
TIMING = ("seconds", "_ms", "load_seconds", "peak_rss_mb", "backlog", "output", "input")


def test_run_gives_the_figures_of_the_cli(small_map, strata_executable, tmp_path):
    summary, graph, folder = small_map
    cli = run_cli(strata_executable, "run", "small", cwd=tmp_path)
    compared = 0
    for field, value in cli.items():
        if any(t in field for t in TIMING):
            continue
        assert field in summary, field
        assert summary[field] == value, field
        compared += 1
    assert compared >= 20
    assert summary["ate_rmse"] < 0.1 and summary["loops_found"] > 0
    assert graph.node_count() > 100
    assert (folder / "scene_graph.json").exists() and (folder / "view.html").exists()


def test_simulate_a_scene_given_as_yaml_text(strata_executable, tmp_path):
    import subprocess
    text = subprocess.run([strata_executable, "simulate", "small", "--print-scene"], cwd=tmp_path,
                          capture_output=True, text=True, check=True).stdout
    from_text = strata.simulate(text, seed=3)
    by_name = strata.simulate("small", seed=3)
    assert from_text.keyframes == by_name.keyframes > 100 and from_text.has_truth
    assert np.array_equal(from_text.scan(7), by_name.scan(7))  # the same building, the same sensors
    assert from_text.scan(0).shape[1] == 3
    with pytest.raises(strata.Error):
        strata.simulate("rooms: [unclosed\n")


def test_a_mapper_fed_from_python_follows_the_recording():
    dataset = strata.simulate("small")
    mapper = strata.Mapper(layers="full", class_names=dataset.class_names, first_pose=dataset.odometry[0])
    for k in range(120):
        report = mapper.add_keyframe(**dataset.keyframe(k))
        assert report["warnings"] == []
    summary = mapper.optimize()
    assert summary["iterations"] >= 0 and mapper.keyframes == 120
    truth = dataset.truth_poses
    error = [np.linalg.norm(p[:3, 3] - truth[k][:3, 3]) for k, p in enumerate(mapper.poses())]
    assert np.sqrt(np.mean(np.square(error))) < 0.2
    assert len(mapper.scene_graph().nodes(strata.Layer.PLANE)) > 4


def test_the_mapper_warns_about_bad_input():
    mapper = strata.Mapper(layers="odometry")
    mapper.add_keyframe(np.eye(4), np.zeros((0, 3)), timestamp=1.0)
    report = mapper.add_keyframe(np.eye(4), np.array([[np.nan, 0, 0], [1, 2, 0.5]]), timestamp=0.5)
    problems = {w["problem"] for w in report["warnings"]}
    assert "backward_timestamps" in problems or "timestamp_backwards" in problems, problems
    with pytest.raises(strata.InvalidArgument):
        mapper.add_keyframe(np.eye(4), np.zeros((5, 2)))
