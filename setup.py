"""The Python package's build (pyproject.toml): the extension adrcert._core is built by the
project's CMake build, then copied into the package beside its Python files.

Environment:
  ADRCERT_BUILD_DIR   the CMake build directory to use (default: build/python-package); an
                      existing configured tree such as build/ is reused as it is
  ADRCERT_CMAKE_ARGS  extra arguments for configuring a new build directory
"""
import os
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))
os.makedirs(os.path.join(HERE, "build"), exist_ok=True)  # setuptools' own build and egg-info go here


def version():
    with open(os.path.join(HERE, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(adrcert VERSION ([0-9.]+)", f.read())
    if m is None:
        raise RuntimeError("CMakeLists.txt: project(adrcert VERSION ...) not found")
    return m.group(1)


class CMakeBuild(build_ext):
    """Builds the CMake target adrcert_python and takes its extension module."""

    def build_extension(self, ext):
        build_dir = os.path.abspath(os.environ.get("ADRCERT_BUILD_DIR")
                                    or os.path.join(HERE, "build", "python-package"))
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            subprocess.run(["cmake", "-S", HERE, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                            "-DADRCERT_BUILD_TESTS=OFF", "-DADRCERT_BUILD_BENCHMARKS=OFF",
                            "-DPython3_EXECUTABLE=" + sys.executable,
                            *shlex.split(os.environ.get("ADRCERT_CMAKE_ARGS", ""))], check=True)
        subprocess.run(["cmake", "--build", build_dir, "--target", "adrcert_python",
                        "-j", str(os.cpu_count() or 2)], check=True)
        package = os.path.join(build_dir, "python", "adrcert")
        built = [f for f in os.listdir(package) if f.startswith("_core.") and f.endswith(".so")]
        if len(built) != 1:
            raise RuntimeError("%s: expected one extension _core.*.so, found %s" % (package, built))
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(package, built[0]), target)


setup(
    version=version(),
    packages=["adrcert"],
    package_dir={"adrcert": "apps/python/adrcert"},
    package_data={"adrcert": ["py.typed", "*.pyi"]},
    ext_modules=[Extension("adrcert._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": os.path.join("build", "setuptools")},
             "egg_info": {"egg_base": os.path.join("build")}},
    zip_safe=False,
)
