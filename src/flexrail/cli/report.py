"""``flexrail report``: a self-contained HTML report of a result file."""

from __future__ import annotations

import argparse
from pathlib import Path

from flexrail.cli.logging_options import add_logging_options, configure_logging, say


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "report",
        help="write a self-contained HTML report (parameters, figures, index tables, warnings)",
        description="Write one HTML file with the run parameters, the characteristic frequencies (Hz), "
        "the running-safety indices (Y/Q, dQ/Q, lateral axle force against Prud'homme) and the Sperling "
        "ride index with their cited limits, on a curved layout the curving summary (per circular part and "
        "wheel: angle of attack, quasi-static Y, Q and flange force, Y/Q, sum Y, wheel unloading against their "
        "limits, and Y, Q, a_q along the track), the components at fs, 2fs, fb1, fb2, figures (embedded PNG) "
        "and warnings (a limit exceeded, a record too short for the requested resolution).",
    )
    parser.add_argument("results", help="result file (.nc)")
    parser.add_argument("-o", "--output", metavar="FILE", help="HTML file (default: RESULTS.html next to the results)")
    add_logging_options(parser)
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from flexrail.report import write_report
    from flexrail.results.io import open_results

    log = configure_logging(args)
    ds = open_results(args.results)
    out = args.output or str(Path(args.results).with_suffix(".html"))
    write_report(ds, out, title=f"flexrail report: {Path(args.results).name}")
    log.info("report written to %s", out)
    say(args, f"report written to {out}")
    return 0
