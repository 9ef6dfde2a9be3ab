"""flexrail's Numba cache locator: kernels cached by their path inside the package and the sources' hash,
so a cache compiled from the same sources at another path (the wheel's build folder) loads without compiling
(flexrail._numba_locator, flexrail._numba_cache; setup.py ships such a cache)."""

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import flexrail
from flexrail._numba_cache import install_shipped, source_stamp

PACKAGE = Path(flexrail.__file__).resolve().parent


def _python(code: str, env_extra: dict, pythonpath: Path | None = None) -> str:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "FLEXRAIL_"))}
    env.update(env_extra)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    proc = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=env, capture_output=True, text=True,
                          timeout=300, cwd=str(pythonpath or os.getcwd()))
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip()


PROBE = """
    import os, flexrail
    from flexrail.contact.creep import she_factor
    she_factor(1.0, 2.0)
    loc = she_factor._cache._impl.locator
    print(type(loc).__name__, loc.get_cache_path(), flexrail.__file__, sum(she_factor.stats.cache_hits.values()))
"""


def test_a_cache_compiled_at_another_path_loads_without_compiling(tmp_path):
    # 1. compile a small kernel with the package where it is
    first = tmp_path / "cache1"
    name, path, where, hits = _python(PROBE, {"FLEXRAIL_CACHE_DIR": str(first)}).split()
    stamp = source_stamp()
    assert name == "FlexrailLocator" and hits == "0"
    assert Path(path) == first / "numba" / stamp / "flexrail" / "contact" / "creep"
    # 2. the same sources at another path (a copy of the package), a fresh cache folder holding a copy of the
    # first one's flexrail part: Numba's own locators would key it by the new absolute path and miss
    site = tmp_path / "site"
    shutil.copytree(PACKAGE, site / "flexrail", ignore=shutil.ignore_patterns("__pycache__", "_kernels"))
    second = tmp_path / "cache2"
    shutil.copytree(first / "numba" / stamp / "flexrail", second / "numba" / stamp / "flexrail")
    name, path, where, hits = _python(PROBE, {"FLEXRAIL_CACHE_DIR": str(second)}, site).split()
    assert Path(where).resolve().parent == (site / "flexrail").resolve()  # the copy was imported
    assert name == "FlexrailLocator" and int(hits) >= 1  # loaded from the cache, not compiled


def test_other_functions_keep_numbas_locators(tmp_path):
    (tmp_path / "tiny.py").write_text("from numba import njit\n\n@njit(cache=True)\ndef f(x):\n    return x + 1.0\n")
    out = _python("""
        import flexrail, tiny
        tiny.f(1.0)
        print(type(tiny.f._cache._impl.locator).__name__)
    """, {"FLEXRAIL_CACHE_DIR": str(tmp_path / "c")}, tmp_path)
    assert out == "UserProvidedCacheLocator"


def test_the_shipped_cache_is_copied_once(tmp_path):
    shipped = tmp_path / "shipped"
    (shipped / "abc" / "solver" / "kernel").mkdir(parents=True)
    (shipped / "abc" / "solver" / "kernel" / "kernel.run_chunk-1.py311.nbi").write_bytes(b"index")
    target = tmp_path / "user" / "flexrail"
    assert install_shipped("abc", target, shipped)
    assert (target / "solver" / "kernel" / "kernel.run_chunk-1.py311.nbi").read_bytes() == b"index"
    (shipped / "abc" / "solver" / "kernel" / "kernel.run_chunk-1.py311.nbi").write_bytes(b"newer")
    assert not install_shipped("abc", target, shipped)  # the time loop's index is there: left as it is
    assert (target / "solver" / "kernel" / "kernel.run_chunk-1.py311.nbi").read_bytes() == b"index"
    assert not install_shipped("other", tmp_path / "user2", shipped)  # nothing shipped for other sources


def test_a_cache_folder_of_ones_own_wins_over_inherited_variables(tmp_path):
    """A subprocess that inherits flexrail's variables but sets its own NUMBA_CACHE_DIR (a cold-cache benchmark)
    gets Numba's locator and that folder, not flexrail's warm cache."""
    env = {"FLEXRAIL_NUMBA_DIR": str(tmp_path / "warm" / "flexrail"), "FLEXRAIL_SOURCE_STAMP": source_stamp(),
           "NUMBA_CACHE_LOCATOR_CLASSES": "flexrail._numba_locator.FlexrailLocator,UserProvidedCacheLocator",
           "NUMBA_CACHE_DIR": str(tmp_path / "own")}
    out = _python("""
        import flexrail
        from flexrail.contact.creep import she_factor
        she_factor(1.0, 2.0)
        print(type(she_factor._cache._impl.locator).__name__, she_factor._cache._impl.locator.get_cache_path())
    """, env)
    name, path = out.split()
    assert name == "UserProvidedCacheLocator" and Path(path).is_relative_to(tmp_path / "own")
