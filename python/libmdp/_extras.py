"""The optional dependencies: Gymnasium (environments) and Stable-Baselines3 (libmdp.sb3, libmdp.tune).

The package itself needs only numpy; a feature that needs more names what to install when it is used."""

from __future__ import annotations

import importlib
from types import ModuleType

# module -> (what it is, the pip requirement of the versions the toolkit is tested with)
EXTRAS = {
    "gymnasium": ("Gymnasium", "gymnasium==1.0.0"),
    "stable_baselines3": ("Stable-Baselines3", "stable-baselines3==2.4.1"),
    "torch": ("PyTorch", "torch (Debian: python3-torch)"),
    "optuna": ("Optuna", "optuna (Debian: python3-optuna)"),
}


def missing_message(module: str, feature: str) -> str:
    name, requirement = EXTRAS[module]
    return (f"{feature} needs {name}, which is not importable here: install it "
            f"(pip install '{requirement}') or put it on PYTHONPATH")


def require(module: str, feature: str) -> ModuleType:
    """Imports `module`, or raises ImportError naming the feature and what to install."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise ImportError(missing_message(module, feature)) from e


def available(module: str) -> bool:
    try:
        importlib.import_module(module)
    except ImportError:
        return False
    return True
