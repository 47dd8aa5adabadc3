"""pip's way to the Python module, with Debian's pip and setuptools and no download:

    /usr/bin/python3 -m pip install --no-build-isolation --no-index --target DIR .

CMake builds the library and the module `granpile._granpile` (bindings/) in a build folder of
its own; the package gets the module, its __init__.py and the libgomp alias the module loads
first (cmake/Dependencies.cmake), which it finds beside itself. `make` builds the same package
into build/release/python/ without pip.
"""

import glob
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        subprocess.run(["cmake", "-S", ROOT, "-B", build, "-G", "Ninja",
                        "-DCMAKE_BUILD_TYPE=Release", "-DGRANPILE_BUILD_TESTS=OFF",
                        "-DGRANPILE_PYTHON=ON", "-DGRANPILE_MPI=OFF",
                        f"-DPython_EXECUTABLE={sys.executable}"], check=True)
        subprocess.run(["cmake", "--build", build, "--target", "granpile_python", "-j",
                        str(os.cpu_count() or 2)], check=True)
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copy2(glob.glob(os.path.join(build, "python", "granpile", "_granpile*.so"))[0],
                     target)
        shutil.copy2(os.path.join(build, "openmp", "libgomp.so.1"),
                     os.path.join(os.path.dirname(target), "libgomp.so.1"))


setup(
    name="granpile",
    version="0.1.0",
    description="Static granular piles in 2D by discrete-element simulation",
    packages=["granpile"],
    package_dir={"granpile": "bindings/granpile"},
    ext_modules=[Extension("granpile._granpile", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
)
