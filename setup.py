"""Build hook: compile the Numba kernels while the wheel is built and ship them (flexrail._aot).

Everything else about the package is in pyproject.toml. The step runs for ``pip install .`` (a wheel), not
for editable installs (``pip install -e .``: the kernels compile into the user's cache on the first run, as
the sources may change). Set FLEXRAIL_NO_AOT=1 to skip it. It never fails the build: without it the first
run compiles (about 40 s).
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyWithKernels(build_py):
    def run(self):
        super().run()
        dest = os.path.join(os.path.abspath(self.build_lib), "flexrail")
        # a build folder kept from an earlier build (pip builds in the source tree) may hold kernels of other
        # sources: never ship those
        shutil.rmtree(os.path.join(dest, "_kernels"), ignore_errors=True)
        if getattr(self, "editable_mode", False) or os.environ.get("FLEXRAIL_NO_AOT"):
            return
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory() as tmp:
            env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
            # pip's isolated build environment reaches its packages through PYTHONPATH: keep it, put the
            # freshly built package first
            path = [os.path.abspath(self.build_lib)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
            env.update(PYTHONPATH=os.pathsep.join(path), FLEXRAIL_CACHE_DIR=tmp, PYTHONDONTWRITEBYTECODE="1",
                       NUMBA_NUM_THREADS="1")
            try:
                proc = subprocess.run([sys.executable, "-m", "flexrail._aot", dest], env=env, cwd=tmp,
                                      capture_output=True, text=True, timeout=1800)
                out = (proc.stdout + proc.stderr).strip().splitlines()
                print(f"flexrail: kernels compiled for the wheel in {time.perf_counter() - t0:.0f} s "
                      f"(rc {proc.returncode}): {out[-1] if out else ''}")
                if proc.returncode != 0:
                    print("\n".join(out[-30:]))
            except Exception as exc:  # noqa: BLE001  (never fail the install for it)
                print(f"flexrail: kernels not compiled at install ({exc}); the first run compiles them")


setup(cmdclass={"build_py": BuildPyWithKernels})
