"""Pose-graph optimization from Python: a graph built by hand with a known optimum, g2o files, and the same figures
as `strata optimize`."""
import math

import numpy as np
import pytest

import strata
from conftest import require_data, run_cli


def planar(x, y, theta):
    return np.array([x, y, theta])


def test_a_consistent_square_has_zero_cost():
    g = strata.PoseGraph(2)
    steps = [planar(1, 0, math.pi / 2)] * 4
    pose = np.zeros(3)
    for i in range(4):
        g.add_pose(i, pose + np.array([0.1 * i, -0.05 * i, 0.02]))  # a perturbed start
        pose = pose  # the initial estimates are wrong; the edges are exact
    for i in range(4):
        g.add_edge(i, (i + 1) % 4, steps[i])
    result = strata.optimize(g, init="odometry")
    assert result["converged"]
    assert result["final_cost"] < 1e-16
    p = result["poses"]
    assert np.allclose(p[1][:2] - p[0][:2], [math.cos(p[0][2]), math.sin(p[0][2])], atol=1e-8)


def test_a_3d_chain_with_a_loop():
    g = strata.PoseGraph(3)
    step = np.eye(4)
    step[0, 3] = 1.0
    for i in range(5):
        g.add_pose(i, np.eye(4))
    for i in range(4):
        g.add_edge(i, i + 1, step)
    loop = np.eye(4)
    loop[0, 3] = 4.0
    g.add_edge(0, 4, loop, information=np.eye(6) * 10)
    g.fix(0)
    result = strata.optimize(g, init="chordal", certify=True)
    assert result["dimension"] == 3 and result["final_cost"] < 1e-12
    assert np.allclose(result["poses"][4][:3, 3], [4, 0, 0], atol=1e-6)
    assert result["certificate"]["certified"]


def test_bad_poses_are_refused():
    g = strata.PoseGraph(3)
    with pytest.raises(strata.InvalidArgument):
        g.add_pose(0, np.ones((4, 4)))
    with pytest.raises(strata.InvalidArgument):
        strata.PoseGraph(4)
    with pytest.raises(strata.InvalidArgument):
        strata.optimize(strata.PoseGraph(2), objective="nonsense")


def test_a_g2o_file_gives_the_figures_of_the_cli(data_dir, strata_executable, tmp_path):
    path = require_data(data_dir, "posegraph/SE-Sync/intel.g2o")
    result = strata.optimize(path, objective="chi2", init="chordal")
    cli = run_cli(strata_executable, "optimize", path, cwd=tmp_path)
    for field in ("initial_cost", "final_cost", "chi2", "iterations", "edges"):
        assert result[field] == pytest.approx(cli[field], rel=1e-9), field
    # Written and read back, the optimized poses are the same to the 17 digits g2o files keep.
    out = str(tmp_path / "intel_opt.g2o")
    strata.write_g2o(out, strata.read_pose_graph(path), result["poses"])
    again = strata.read_pose_graph(out)
    assert again.dimension == 2 and len(again.poses) == len(result["poses"])
    assert np.allclose(again.poses[100], result["poses"][100], atol=1e-12)
    assert strata.optimize(again, init="file")["final_cost"] == pytest.approx(result["final_cost"], rel=1e-6)


def test_malformed_g2o_is_a_located_parse_error(tmp_path):
    bad = tmp_path / "bad.g2o"
    bad.write_text("VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 x 0 0 1 0 0 1 0 1\n")
    with pytest.raises(strata.ParseError, match="bad.g2o:2"):
        strata.read_pose_graph(str(bad))
