"""Assemble docs/validation.md from the per-area sections in docs/validation/*.md.

The area pages are written next to the code and tests of each area; this script puts them on
one page, in a fixed order, with their headings demoted one level and figure paths rewritten.
Run from the repository root:  python tools/merge_validation.py
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ORDER = [("axle-modes.md", "Axle bending modes (issue 2)"), ("contact.md", "Wheel–rail contact (issue 3)"),
         ("track.md", "Ballasted track (issue 4)"), ("excitation.md", "Excitation (issue 5)"),
         ("coupled.md", "The coupled simulation (issue 6)"), ("post.md", "Results and post-processing (issue 7)"),
         ("sweep.md", "Parameter studies on Dask (issue 8)"),
         ("gyroscopic.md", "The spinning wheelset (issue 11)"),
         ("wheelset-in-contact.md", "The flexible wheelset in contact (issue 11 s.3)"),
         ("paper.md", "The paper tested again (issue 11 s.4)"),
         ("performance.md", "Performance (issue 12)"),
         ("creep_laws.md", "Creep laws: FASTSIM and Polach (issue 13)"),
         ("robustness.md", "Robustness of the inputs (issue 13)"),
         ("stability.md", "Running stability (issue 14)"),
         ("curves.md", "Curved track (issue 15)")]

HEADER = """# Validation

Every comparison flexrail makes against the paper, the references and independent models, with the numbers
seen on the development machine. Each entry names its test or script; run the tests with `python -m pytest`.
The paper's figures and statements are gone through one by one in `docs/paper-reproduction.md`.
This page is assembled from `docs/validation/*.md` by `tools/merge_validation.py`.

"""


def section(path: Path, title: str, number: int) -> str:
    text = path.read_text().strip().splitlines()
    body = text[1:] if text and text[0].startswith("#") else text
    out = [f"## {number}. {title}", ""]
    for line in body:
        if line.startswith("#"):  # every sub-heading of an area page becomes a level-3 heading
            line = "### " + line.lstrip("#").strip()
        line = re.sub(r"\]\((?!http|/|\.\./|validation/)([^)]+\.(?:png|svg))\)", r"](validation/\1)", line)
        out.append(line)
    return "\n".join(out).rstrip() + "\n\n"


def main() -> None:
    parts = [HEADER]
    for i, (name, title) in enumerate(ORDER, start=1):
        path = ROOT / "docs" / "validation" / name
        if path.exists():
            parts.append(section(path, title, i))
    (ROOT / "docs" / "validation.md").write_text("".join(parts))


if __name__ == "__main__":
    main()
