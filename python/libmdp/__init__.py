"""libmdp: the toolkit's problems as Gymnasium environments, a vector environment stepped in C++,
and Python policies scored by the toolkit's evaluator (docs/python.md).

Only numpy is required: loading problems and libmdp.evaluate work without Gymnasium; the
environments (make, make_vec, ...) import Gymnasium when first used and say what to install if it
is missing."""

from ._evaluate import Results, as_policy, evaluate
from ._extras import available as _available
from ._extras import require as _require
from ._problem import ActionCodec, load_problem
from ._registration import problem_path, problems_dir
from .libmdp_ext import ConfigError, Error, NumericError

__version__ = "0.1.0"
__all__ = [
    "ActionCodec", "ConfigError", "Error", "MdpEnv", "MdpVectorEnv", "NumericError", "Results", "as_policy",
    "evaluate", "evaluate_batched", "load_problem", "make", "make_vec", "problem_path", "problems_dir", "register_envs",
]

# Names that need Gymnasium: module -> attributes, imported on first access (PEP 562).
_GYMNASIUM_NAMES = {"._env": ("MdpEnv", "make"), "._vector": ("MdpVectorEnv", "make_vec"),
                    "._registration": ("register_envs",), "._batched": ("evaluate_batched",)}


def __getattr__(name):
    for module, names in _GYMNASIUM_NAMES.items():
        if name in names:
            _require("gymnasium", f"libmdp.{name}")
            import importlib

            value = getattr(importlib.import_module(module, __name__), name)
            globals()[name] = value
            return value
    raise AttributeError(f"module 'libmdp' has no attribute {name!r}")


if _available("gymnasium"):
    from ._registration import register_envs

    register_envs()
