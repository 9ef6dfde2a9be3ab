"""The first-run note of ``flexrail run``: it reads where Numba keeps a kernel's cache index."""

import os
import subprocess
import sys
import textwrap


def _python(code: str, numba_dir, cwd) -> str:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(numba_dir))
    proc = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], env=env, cwd=cwd, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip()


def test_empty_numba_cache_gives_the_note(tmp_path):
    out = _python("""
        from flexrail.solver.compiled import FIRST_RUN_MESSAGE, first_run_message, kernels_cached
        print(kernels_cached(), first_run_message() == FIRST_RUN_MESSAGE)
    """, tmp_path / "numba", tmp_path)
    assert out == "False True"


def test_the_index_path_is_where_numba_writes_its_cache(tmp_path):
    # the same private attribute kernels_cached reads, on a small cached function: False before
    # the first call, True after it (so a Numba that moves its index fails here, not silently)
    (tmp_path / "tiny.py").write_text("from numba import njit\n\n@njit(cache=True)\ndef f(x):\n    return x + 1.0\n")
    out = _python("""
        import os, tiny
        index = tiny.f._cache._cache_file._index_path
        before = os.path.isfile(index)
        tiny.f(1.0)
        print(before, os.path.isfile(index))
    """, tmp_path / "numba", tmp_path)
    assert out == "False True"


def test_the_folder_look_finds_the_index_numba_would_write(tmp_path):
    # with flexrail's own cache folder, kernels_cached looks for the time loop's index by a file pattern
    # instead of importing the kernels (a sweep's driver asks it); the index Numba names for run_chunk must
    # match that pattern, and the look must go from False to True when that file appears
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "FLEXRAIL_"))}
    env["FLEXRAIL_CACHE_DIR"] = str(tmp_path / "cache")
    proc = subprocess.run([sys.executable, "-c", textwrap.dedent("""
        import os
        from pathlib import Path
        from flexrail.solver.compiled import kernels_cached
        before = kernels_cached()
        from flexrail.solver.kernel import run_chunk
        index = Path(run_chunk._cache._cache_file._index_path)
        index.parent.mkdir(parents=True, exist_ok=True)
        index.write_bytes(b"")
        print(before, kernels_cached(), index.is_relative_to(os.environ["FLEXRAIL_NUMBA_DIR"]))
    """)], env=env, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "False True True"
