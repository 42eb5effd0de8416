"""Builds particlebox._core with the project's CMake (python/CMakeLists.txt)
for the Python running pip; pyproject.toml has the metadata. No network:
CMake finds Eigen, toml++, OSMesa and pybind11 from Debian's packages."""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = ROOT / "build-pip"  # its own CMake tree, beside the developer's build/
        package = build / "python-package"
        configure = ["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                     f"-DPython_EXECUTABLE={sys.executable}", "-DPARTICLEBOX_BUILD_TESTS=OFF",
                     f"-DPB_PYTHON_DIR={package}"]
        configure += os.environ.get("CMAKE_ARGS", "").split()
        subprocess.run(configure, check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(build), "--target", "particlebox_core", "-j", jobs], check=True)
        built = next((package / "particlebox").glob("_core*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(ext_modules=[Extension("particlebox._core", sources=[])], cmdclass={"build_ext": CMakeBuild})
