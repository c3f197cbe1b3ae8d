"""A machine without Gymnasium/SB3 and without the shared folder: a fresh tree configured with
-DMDP_THIRD_PARTY_PYTHON=/none (the folder ignored) and no PYTHONPATH registers one Python test,
python_skipped, that CTest reports as skipped with the line naming what to install (the line `make
test` prints after CTest's summary); under MDP_REQUIRE_PYTHON=1 (.ci/run) the same test fails."""

import os
import subprocess
import sys

import pytest
from conftest import SOURCE_DIR

# The interpreter alone, as on a machine where only Debian's packages are installed.
BARE = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "HOME": os.environ.get("HOME", "/tmp")}


def importable_without_pythonpath(module):
    code = f"import importlib.util as u, sys; sys.exit(u.find_spec('{module}') is None)"
    return subprocess.run([sys.executable, "-c", code], env=BARE).returncode == 0


def test_python_tests_skip_and_say_what_to_install(tmp_path):
    if importable_without_pythonpath("gymnasium") and importable_without_pythonpath("stable_baselines3"):
        pytest.skip("this interpreter has Gymnasium and SB3 installed: no tree without them to configure")
    tree = tmp_path / "tree"
    configure = subprocess.run(["cmake", "-S", SOURCE_DIR, "-B", str(tree), "-DCMAKE_BUILD_TYPE=Release",
                                "-DMDP_THIRD_PARTY_PYTHON=/none", f"-DPython3_EXECUTABLE={sys.executable}",
                                "-DMDP_BUILD_BENCH=OFF", "-DMDP_MPI=OFF"],
                               env=BARE, capture_output=True, text=True)
    assert configure.returncode == 0, configure.stdout + configure.stderr
    note = (tree / "python_tests_skipped.txt").read_text()
    assert "cannot import gymnasium stable_baselines3" in note and "pip install gymnasium==1.0.0" in note
    assert note.strip() in configure.stdout  # configure prints it too

    listed = subprocess.run(["ctest", "--test-dir", str(tree), "-N", "-L", "python"], env=BARE,
                            capture_output=True, text=True)
    assert "python_skipped" in listed.stdout and "python_env" not in listed.stdout

    run = subprocess.run(["ctest", "--test-dir", str(tree), "-L", "python", "--output-on-failure", "-V"], env=BARE,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout  # skipped is not failed
    assert "python_skipped (Skipped)" in run.stdout and note.strip() in run.stdout

    required = subprocess.run(["ctest", "--test-dir", str(tree), "-L", "python"],
                              env={**BARE, "MDP_REQUIRE_PYTHON": "1"}, capture_output=True, text=True)
    assert required.returncode != 0 and "python_skipped (Failed)" in required.stdout
