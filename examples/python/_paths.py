"""Import helpers for the examples: libmdp from the build tree, Gymnasium and SB3 from
../shared/third_party/python when they are not importable otherwise."""

import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = os.environ.get("MDP_BUILD_DIR", os.path.join(ROOT, "build"))
CABIN = os.path.join(ROOT, "examples", "cabin", "paper.yaml")


def setup() -> None:
    for path, module in ((os.path.join(BUILD, "python"), "libmdp"),
                         (os.path.join(ROOT, "..", "shared", "third_party", "python"), "gymnasium")):
        try:
            __import__(module)
        except ImportError:
            sys.path.insert(0, os.path.abspath(path))
