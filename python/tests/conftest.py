"""Shared fixtures: the strata executable, the shared data folder, and one mapped `small` building."""
import json
import os
import subprocess

import pytest

import strata


def _in_ci():
    return os.environ.get("CI") in ("true", "1")


@pytest.fixture(scope="session")
def strata_executable():
    path = os.environ.get("STRATA_EXECUTABLE", "")
    if not path or not os.path.exists(path):
        pytest.fail("STRATA_EXECUTABLE must name the strata program (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def data_dir():
    return os.environ.get("STRATA_DATA_DIR", os.path.join(os.path.dirname(__file__), "../../../shared/data"))


def require_data(data_dir, relative):
    """The path of a shared data file; fails under CI (CI=true) and skips elsewhere when it is missing."""
    path = os.path.join(data_dir, relative)
    if not os.path.exists(path):
        message = f"data file {path} not found; set STRATA_DATA_DIR to the shared data folder"
        if _in_ci():
            pytest.fail(message + " (CI=true)")
        pytest.skip(message)
    return path


@pytest.fixture(scope="session")
def small_map(tmp_path_factory):
    """`strata.run('small')` once for the whole session: its summary, its map, and the folder it wrote."""
    out = tmp_path_factory.mktemp("small_map")
    summary, graph = strata.run("small", output=str(out / "map"))
    return summary, graph, out / "map"


def run_cli(executable, *args, cwd):
    """Runs strata with --json; its last stdout line, parsed."""
    done = subprocess.run([executable, *args, "--json"], cwd=cwd, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])
