"""Gymnasium ids: libmdp/CabinPaper-v0, libmdp/CabinEV-v0, libmdp/MountainCar-v0 and libmdp/Problem-v0 (problem=PATH)."""

from __future__ import annotations

import os

_HERE = os.path.dirname(os.path.abspath(__file__))


def problems_dir() -> str:
    """The bundled problem files: the source tree's examples/ from a build tree, libmdp/problems installed."""
    try:
        from ._build_paths import PROBLEMS_DIR  # written by CMake into the build tree only

        if os.path.isdir(PROBLEMS_DIR):
            return PROBLEMS_DIR
    except ImportError:
        pass
    return os.path.join(_HERE, "problems")


def problem_path(relative: str) -> str:
    """A bundled problem file, e.g. problem_path("cabin/paper.yaml")."""
    path = os.path.join(problems_dir(), relative)
    if not os.path.exists(path):
        raise FileNotFoundError(f"bundled problem {relative} not found under {problems_dir()}")
    return path


def _env(problem: str, **kwargs):
    from ._env import MdpEnv

    return MdpEnv(problem, **kwargs)


def _vec(problem: str, num_envs: int = 1, **kwargs):
    from ._vector import MdpVectorEnv

    return MdpVectorEnv(problem, num_envs, **kwargs)


# Module-level entry points (not closures), so that specs and environments pickle.
def cabin_paper(**kwargs):
    return _env(problem_path("cabin/paper.yaml"), **kwargs)


def cabin_paper_vec(num_envs: int = 1, **kwargs):
    return _vec(problem_path("cabin/paper.yaml"), num_envs, **kwargs)


def cabin_ev(**kwargs):
    return _env(problem_path("cabin/ev.yaml"), **kwargs)


def cabin_ev_vec(num_envs: int = 1, **kwargs):
    return _vec(problem_path("cabin/ev.yaml"), num_envs, **kwargs)


def mountain_car(**kwargs):
    return _env(problem_path("mountaincar/mountaincar.yaml"), **kwargs)


def mountain_car_vec(num_envs: int = 1, **kwargs):
    return _vec(problem_path("mountaincar/mountaincar.yaml"), num_envs, **kwargs)


IDS = {
    "libmdp/CabinPaper-v0": ("libmdp._registration:cabin_paper", "libmdp._registration:cabin_paper_vec"),
    "libmdp/CabinEV-v0": ("libmdp._registration:cabin_ev", "libmdp._registration:cabin_ev_vec"),
    "libmdp/MountainCar-v0": ("libmdp._registration:mountain_car", "libmdp._registration:mountain_car_vec"),
    "libmdp/Problem-v0": ("libmdp._registration:_env", "libmdp._registration:_vec"),
}


def register_envs() -> None:
    """Registers the ids (idempotent)."""
    import gymnasium as gym

    for env_id, (entry, vector_entry) in IDS.items():
        if env_id not in gym.registry:
            gym.register(env_id, entry_point=entry, vector_entry_point=vector_entry)
