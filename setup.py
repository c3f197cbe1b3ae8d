"""setuptools build of the Python package libmdp (`pip install --no-build-isolation --no-index .`).

setuptools packages the pure-Python layer (python/libmdp) and the bundled problems; CMake builds the
one extension, libmdp_ext, with the toolkit's core library beside it (no tests, no benchmarks). Set
LIBMDP_CMAKE_BUILD_DIR to an already configured build tree (e.g. build/) to reuse what it has built;
otherwise a tree is configured in build-pip/cmake. LIBMDP_BUILD_BASE moves setuptools' own
build folder (default build-pip/setuptools)."""

import glob
import os
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build import build
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = os.path.dirname(os.path.abspath(__file__))
# What cmake --install bundles: the problems, and the drive cycles examples/cabin/ev.yaml reads.
BUNDLED = (("examples/cabin", "problems/cabin"), ("examples/mountaincar", "problems/mountaincar"),
           ("data/drive-cycles", "data/drive-cycles"))


def run(cmd):
    print("+", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


class BuildBase(build):
    def initialize_options(self):
        super().initialize_options()
        self.build_base = os.environ.get("LIBMDP_BUILD_BASE") or os.path.join(ROOT, "build-pip", "setuptools")


class CMakeExtension(build_ext):
    """Builds libmdp_ext with CMake, installs its component (the rpath rewritten to find the core
    library beside it) into a staging folder and copies both files into the package."""

    def build_extension(self, ext):
        tree = os.environ.get("LIBMDP_CMAKE_BUILD_DIR") or os.path.join(ROOT, "build-pip", "cmake")
        if not os.path.exists(os.path.join(tree, "CMakeCache.txt")):
            run(["cmake", "-S", ROOT, "-B", tree, "-DCMAKE_BUILD_TYPE=Release", "-DMDP_BUILD_TESTS=OFF",
                 "-DMDP_BUILD_BENCH=OFF", "-DMDP_MPI=OFF", "-DMDP_PYTHON=ON", f"-DPython3_EXECUTABLE={sys.executable}"])
        run(["cmake", "--build", tree, "--target", "libmdp_ext", "-j", str(os.cpu_count() or 1)])
        stage = os.path.abspath(os.path.join(self.build_temp, "libmdp-stage"))
        shutil.rmtree(stage, ignore_errors=True)
        run(["cmake", "--install", tree, "--component", "python_ext", "--prefix", stage])
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        found = glob.glob(os.path.join(stage, "**", "libmdp_ext*.so"), recursive=True)
        if len(found) != 1 or not found[0].endswith(suffix):
            sys.exit(f"libmdp: the CMake tree {tree} built {found}, not one libmdp_ext{suffix} for this Python "
                     f"({sys.executable}); configure it with -DPython3_EXECUTABLE={sys.executable}")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(found[0], target)
        for core in glob.glob(os.path.join(os.path.dirname(found[0]), "libmdp.so.*")):
            if not os.path.islink(core) or core.count(".so.") == 1:  # the soname's file, resolved
                shutil.copyfile(core, os.path.join(os.path.dirname(target), os.path.basename(core)))


class WithProblems(build_py):
    """The bundled problem files go into libmdp/problems (the registered ids find them there)."""

    def run(self):
        super().run()
        for source, dest in BUNDLED:
            dest = os.path.join(self.build_lib, "libmdp", dest)
            shutil.rmtree(dest, ignore_errors=True)
            shutil.copytree(os.path.join(ROOT, source), dest)


setup(
    ext_modules=[Extension("libmdp.libmdp_ext", sources=[])],
    cmdclass={"build": BuildBase, "build_ext": CMakeExtension, "build_py": WithProblems},
)
