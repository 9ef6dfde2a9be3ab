"""The first run after ``pip install .`` (issue 12): the kernels compiled while the wheel is built.

Run:  python benches/bench_install.py [--json OUT]

In a temporary folder: a fresh clone of the repository's committed state (pip builds in the source tree, so
each case gets its own), a fresh venv, ``pip install <clone>`` (non-editable: setup.py compiles the Numba
kernels into the wheel, flexrail._aot), then ``flexrail run --set solver.duration=0.2`` twice with an empty
FLEXRAIL_CACHE_DIR (a user who never ran flexrail), and the same first run with the shipped kernels switched
off (FLEXRAIL_NO_AOT=1 at install) for the comparison. Reports the install wall time, the first and second
run wall times and whether the first run printed the compile note. Needs the package index (pip) and
a few minutes; timings are reported, never asserted.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _timed(cmd: list[str], env: dict, cwd: str) -> tuple[float, str]:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True, timeout=3600)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    return time.perf_counter() - t0, proc.stdout + proc.stderr


def case(tmp: Path, aot: bool) -> dict:
    venv = tmp / ("venv_aot" if aot else "venv_plain")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "FLEXRAIL_", "VIRTUAL_ENV"))}
    if not aot:
        env["FLEXRAIL_NO_AOT"] = "1"
    src = tmp / ("src_aot" if aot else "src_plain")
    subprocess.run(["git", "clone", "-q", str(REPO), str(src)], check=True)
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    install, _ = _timed([str(venv / "bin" / "pip"), "install", "-q", str(src)], env, str(tmp))
    run_env = dict(env, FLEXRAIL_CACHE_DIR=str(tmp / f"cache_{aot}"))
    cmd = [str(venv / "bin" / "flexrail"), "run", "--set", "solver.duration=0.2", "-o", str(tmp / "r.nc")]
    first, out = _timed(cmd, run_env, str(tmp))
    second, _ = _timed(cmd, run_env, str(tmp))
    return {"install_s": install, "first_run_s": first, "second_run_s": second,
            "compile_note": "first run of this flexrail version" in out}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", help="write the results as JSON here")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        results = {"shipped_kernels": case(Path(tmp), True), "compile_at_first_run": case(Path(tmp), False)}
    print("| install | pip install . [s] | first flexrail run, 0.2 s [s] | second run [s] | compile note |")
    print("|---|---|---|---|---|")
    for label, r in results.items():
        print(f"| {label} | {r['install_s']:.0f} | {r['first_run_s']:.1f} | {r['second_run_s']:.1f} | {r['compile_note']} |")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
