"""``flexrail compare``: the same case with rigid and with flexible wheelsets (paper Figs. 9-13)."""

from __future__ import annotations

import argparse

from flexrail.cli.common import add_config_options, config_from_args
from flexrail.cli.logging_options import add_logging_options, configure_logging, say, show_progress


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "compare",
        help="run rigid and flexible wheelsets on the same track; figures and a summary table",
        description="Run the configuration three times: rigid wheelsets (axle.n_modes = 0), flexible "
        "wheelsets (the configured modes, 2 if none), both with the same irregularity (seed), speed and "
        "track, and the flexible case on an ideal track (paper Fig. 9). Writes rigid.nc, flexible.nc, "
        "ideal.nc, the figures fig09..fig13 (PNG) and summary.csv / summary.md into DIR. Forces in the "
        "table are in kN, positions in mm; frequencies in Hz. On a curved layout (track.layout) the ideal run "
        "is left out, the default window lies in the first circular part, and the table adds the curving "
        "values (quasi-static means in each circular part: flange force, Y, Y/Q, sum Y, angle of attack, "
        "bending coordinates) with the figure curving_outer_wheel.png.",
    )
    add_config_options(parser)
    parser.add_argument("-o", "--output", metavar="DIR", default="compare", help="output folder (default: ./compare)")
    parser.add_argument("--window", nargs=2, type=float, metavar=("X0", "X1"),
                        help="analysis window in metres of track for the time figures and statistics "
                        "(default: the last 50 m of the steady stage; on a curve, of the steady stage in the "
                        "first circular part that holds the whole car)")
    parser.add_argument("--wheelset", type=int, default=1, choices=[1, 2, 3, 4],
                        help="wheelset of the figures, the table's wheel rows and curving rows (default: 1)")
    parser.add_argument("--side", choices=["left", "right"], default="left", help="wheel of the figures (default: left)")
    parser.add_argument("--no-ideal", action="store_true",
                        help="skip the ideal-track run (no Fig. 9; always skipped on a curved layout)")
    parser.add_argument("--stage-boundary", type=float, metavar="SECONDS",
                        help="start of the steady stage [s] (default: estimated from the axle modal damping)")
    add_logging_options(parser)
    parser.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from flexrail.compare import comparison_specs, run_comparison
    from flexrail.config.post import PostSpec
    from flexrail.validate import check

    log = configure_logging(args)
    spec = config_from_args(args)
    for i, case in enumerate(comparison_specs(spec, ideal=not args.no_ideal).values()):
        # the output folder once; every run that the comparison makes, before the first one starts
        check(case, args.output if i == 0 else None, output_kind="directory")
    limits = PostSpec(stage_boundary=args.stage_boundary)
    result = run_comparison(spec, args.output, ideal=not args.no_ideal, window=args.window, wheelset=args.wheelset,
                            side=args.side, limits=limits, progress=show_progress(args))
    for w in result.warnings:
        log.warning(w)
    say(args, f"steady stage from t = {result.boundary:.3f} s; window x = {result.window[0]:.1f}-{result.window[1]:.1f} m")
    for name, path in result.files.items():
        say(args, f"{name:>12}: {path}")
    return 0
