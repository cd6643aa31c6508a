"""pip install --no-build-isolation .  — builds the Python module egress with CMake (the same
build as the programs: python/CMakeLists.txt, target egress_python) and installs the package
python/egress with its extension egress/_core. Needs the Debian packages of scripts/setup.sh.
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
VERSION = re.search(r"project\(egress VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text())[1]


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = Path(self.build_temp).resolve() / "cmake"
        subprocess.check_call([
            "cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
            "-DEGRESS_BUILD_TESTS=OFF", "-DEGRESS_BUILD_BENCH=OFF",
            f"-DPython_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "egress_python",
                               "-j", str(os.cpu_count() or 1)])
        built = next((build / "python" / "egress").glob("_core*.so"))
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(
    name="egress",
    version=VERSION,
    description="Wheeled vehicles exiting from the riverine environment (EGRES3 model), from Python",
    packages=["egress"],
    package_dir={"egress": "python/egress"},
    ext_modules=[Extension("egress._core", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    python_requires=">=3.9",
    zip_safe=False,
)
