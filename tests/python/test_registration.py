"""Registered ids work from the build tree and from an installed prefix."""

import os
import subprocess
import sys

import gymnasium as gym
from conftest import BUILD_DIR, CABIN, THIRD_PARTY

import libmdp


def test_bundled_ids():
    cabin = gym.make("libmdp/CabinPaper-v0")
    assert cabin.unwrapped.problem.name == "cabin-paper"
    obs, _ = cabin.reset(seed=0)
    assert obs in cabin.observation_space
    car = gym.make("libmdp/MountainCar-v0")
    assert car.unwrapped.problem.name == "mountain-car" and car.action_space.n == 3
    any_problem = gym.make("libmdp/Problem-v0", problem=CABIN, overrides={"horizon": 3})
    any_problem.reset(seed=0)
    assert any_problem.step(0)[3] is False and any_problem.step(0)[3] is False and any_problem.step(0)[3] is True


def test_make_vec_uses_the_cpp_batch():
    vec = gym.make_vec("libmdp/CabinPaper-v0", num_envs=16, vectorization_mode="vector_entry_point")
    assert isinstance(vec.unwrapped, libmdp.MdpVectorEnv) and vec.num_envs == 16


def test_installed_prefix(tmp_path):
    """cmake --install into a fresh prefix; a new interpreter that sees only that prefix (and
    Gymnasium) imports libmdp and makes both bundled environments."""
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BUILD_DIR, "--prefix", str(prefix)], check=True, capture_output=True)
    site = [os.path.join(r, d) for r, ds, _ in os.walk(prefix) for d in ds if d == "libmdp"]
    site = [os.path.dirname(s) for s in site if os.path.exists(os.path.join(s, "__init__.py"))]
    assert len(site) == 1, site
    code = ("import gymnasium as gym, libmdp, sys; assert libmdp.__file__.startswith(sys.argv[1]), libmdp.__file__; "
            "e = gym.make('libmdp/CabinPaper-v0'); e.reset(seed=0); e.step(0); "
            "m = gym.make('libmdp/MountainCar-v0'); m.reset(seed=0); print(libmdp.problems_dir())")
    env = {"PATH": os.environ.get("PATH", ""), "PYTHONPATH": site[0] + os.pathsep + THIRD_PARTY}
    out = subprocess.run([sys.executable, "-c", code, str(prefix)], env=env, capture_output=True, text=True,
                         cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().startswith(str(prefix))
