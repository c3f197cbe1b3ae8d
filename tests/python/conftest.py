"""Shared setup of the Python tests (run by CTest: `ctest -L python`; or by hand:
MDP_BUILD_DIR=build-py /usr/bin/python3 -m pytest tests/python)."""

import os
import sys

SOURCE_DIR = os.environ.get("MDP_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BUILD_DIR = os.environ.get("MDP_BUILD_DIR", os.path.join(SOURCE_DIR, "build"))
THIRD_PARTY = os.path.abspath(os.path.join(SOURCE_DIR, "..", "shared", "third_party", "python"))

for path, module in ((os.path.join(BUILD_DIR, "python"), "libmdp"), (THIRD_PARTY, "gymnasium")):
    try:
        __import__(module)
    except ImportError:
        sys.path.insert(0, path)

CABIN = os.path.join(SOURCE_DIR, "examples", "cabin", "paper.yaml")
MOUNTAINCAR = os.path.join(SOURCE_DIR, "examples", "mountaincar", "mountaincar.yaml")
MDP = os.path.join(BUILD_DIR, "mdp")


def example_overrides(path):
    """Points a file's `plugins:` at this build's plugin libraries (the examples name build/)."""
    with open(path) as f:
        text = f.read()
    if "libmdp_fan_noise.so" in text:
        return {"plugins": [os.path.join(BUILD_DIR, "libmdp_fan_noise.so")]}
    return {}
