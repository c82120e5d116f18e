"""Builds fleet._fleet through CMake (python/CMakeLists.txt) for pip, by a build_ext that runs CMake.

Only the module and the libraries it links are built, as static libraries, so the wheel needs
nothing of Fleet's beside it. FLEET_CMAKE_ARGS adds configure options; CMAKE_BUILD_PARALLEL_LEVEL
the build's parallelism (default 2).
"""
import os
import shlex
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        package_dir = Path(self.get_ext_fullpath(ext.name)).resolve().parent
        build_dir = Path(self.build_temp).resolve() / "cmake"
        build_dir.mkdir(parents=True, exist_ok=True)
        configure = [
            "cmake", "-S", str(ROOT), "-B", str(build_dir),
            "-DCMAKE_BUILD_TYPE=Release",
            "-DBUILD_SHARED_LIBS=OFF",
            f"-DFLEET_PYTHON_EXECUTABLE={sys.executable}",
            f"-DFLEET_PYTHON_MODULE_DIR={package_dir}",
            "-DFLEET_BUILD_TESTS=OFF", "-DFLEET_BUILD_BENCHMARKS=OFF",
            "-DFLEET_ENABLE_VTK=OFF", "-DFLEET_ENABLE_RENDER=OFF", "-DFLEET_ENABLE_PYTHON=OFF",
            "-DFLEET_ENABLE_OPENVDB=OFF", "-DFLEET_ENABLE_MPI=OFF",
        ] + shlex.split(os.environ.get("FLEET_CMAKE_ARGS", ""))
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "fleet_numpy",
                        "-j", jobs], check=True)


setup(ext_modules=[CMakeExtension("fleet._fleet")], cmdclass={"build_ext": CMakeBuild})
