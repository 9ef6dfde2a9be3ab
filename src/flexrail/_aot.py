"""Compile flexrail's kernels at install: ``python -m flexrail._aot DEST`` (run by setup.py while pip builds
the wheel).

It runs ``flexrail run`` for a few steps of the default preset (the code path of a user's first run: set-up,
static equilibrium, step check, time loop, recording) with the Numba cache in a temporary folder, then
copies flexrail's part of that cache to ``DEST/_kernels/<hash of the sources>``, which the wheel ships and
the first import copies into the user's cache folder (flexrail._numba_cache). Every kernel's argument types
are the same for every configuration (sizes and options are values, not types), so one run compiles them
all. Numba still checks its version, the Python version and the CPU on load and compiles again where they
differ (a wheel built on another machine).
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path


def main(dest: str) -> int:
    from flexrail._numba_cache import SHIPPED
    from flexrail.cli.main import main as cli

    root, stamp = os.environ.get("FLEXRAIL_NUMBA_DIR"), os.environ.get("FLEXRAIL_SOURCE_STAMP")
    if not root or not stamp:
        print("flexrail._aot: flexrail's Numba locator is not configured (NUMBA_CACHE_DIR set?); nothing shipped")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        rc = cli(["run", "--quiet", "--set", "solver.duration=0.001", "--set", "solver.settling_time=0",
                  "-o", os.path.join(tmp, "aot.nc")])
    if rc != 0:
        return rc
    target = Path(dest) / SHIPPED / stamp
    shutil.copytree(root, target, dirs_exist_ok=True)
    n = sum(1 for _ in target.rglob("*.nbc"))
    print(f"flexrail._aot: {n} compiled kernels shipped in {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
