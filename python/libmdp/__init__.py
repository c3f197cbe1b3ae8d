"""libmdp: the toolkit's problems as Gymnasium environments, a vector environment stepped in C++,
and Python policies scored by the toolkit's evaluator (docs/python.md)."""

from ._env import MdpEnv, make
from ._evaluate import Results, as_policy, evaluate
from ._problem import ActionCodec, load_problem
from ._registration import problem_path, problems_dir, register_envs
from ._vector import MdpVectorEnv, make_vec
from .libmdp_ext import ConfigError, Error, NumericError

__version__ = "0.1.0"
__all__ = [
    "ActionCodec", "ConfigError", "Error", "MdpEnv", "MdpVectorEnv", "NumericError", "Results", "as_policy",
    "evaluate", "load_problem", "make", "make_vec", "problem_path", "problems_dir", "register_envs",
]

register_envs()
