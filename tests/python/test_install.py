"""`pip install --no-build-isolation --no-index .` into a fresh `venv --system-site-packages`:
the setuptools backend (setup.py) reuses this build tree's extension (LIBMDP_CMAKE_BUILD_DIR), a new
interpreter of the venv imports the installed package and Gymnasium's checker passes on the bundled
paper cabin; the venv is removed."""

import os
import shutil
import subprocess
import sys

from conftest import BUILD_DIR, SOURCE_DIR

import gymnasium


def test_pip_install_into_a_venv(tmp_path):
    venv = tmp_path / "venv"
    # --without-pip: the system's pip (python3-pip) is visible through --system-site-packages and
    # installs into the venv; it saves ensurepip's copy of pip (seconds).
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(venv)], check=True)
    python = str(venv / "bin" / "python")
    # Gymnasium from wherever this interpreter has it (the shared folder in this tree), not libmdp.
    gym_path = os.path.dirname(os.path.dirname(gymnasium.__file__))
    env = {"PATH": os.environ.get("PATH", ""), "HOME": str(tmp_path), "PYTHONPATH": gym_path,
           "LIBMDP_CMAKE_BUILD_DIR": BUILD_DIR, "LIBMDP_BUILD_BASE": str(tmp_path / "setuptools"),
           "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    out = subprocess.run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-deps", "-q",
                          SOURCE_DIR], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stdout + out.stderr
    code = ("import sys, warnings, gymnasium as gym, libmdp; from gymnasium.utils.env_checker import check_env\n"
            "assert libmdp.__file__.startswith(sys.prefix), (libmdp.__file__, sys.prefix)\n"
            "assert libmdp.problems_dir().startswith(sys.prefix), libmdp.problems_dir()\n"
            "warnings.simplefilter('error')\n"
            "check_env(gym.make('libmdp/CabinPaper-v0').unwrapped, skip_render_check=True)\n"
            "print(libmdp.__file__)")
    out = subprocess.run([python, "-c", code], env=env, capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().startswith(str(venv))
    shutil.rmtree(venv)
    assert not venv.exists()


def test_the_package_imports_without_gymnasium(tmp_path):
    """Only numpy is a hard dependency: without Gymnasium, `import libmdp` and loading work, and an
    environment names what to install."""
    code = ("import sys; sys.modules['gymnasium'] = None\n"  # makes `import gymnasium` fail
            "import libmdp\n"
            "p = libmdp.load_problem(sys.argv[1]); assert p.name == 'cabin-paper'\n"
            "try:\n    libmdp.make(sys.argv[1])\nexcept ImportError as e:\n    print(e)\n")
    env = {"PATH": os.environ.get("PATH", ""), "PYTHONPATH": os.path.join(BUILD_DIR, "python")}
    out = subprocess.run([sys.executable, "-c", code, os.path.join(SOURCE_DIR, "examples", "cabin", "paper.yaml")],
                         env=env, capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "libmdp.make needs Gymnasium" in out.stdout and "pip install 'gymnasium==1.0.0'" in out.stdout
