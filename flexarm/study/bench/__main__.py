"""``python -m flexarm.study.bench``: the command line of :mod:`flexarm.study.bench`.

python -m flexarm.study.bench --json --output data/results/bench.json   (the run notebook 11 reads)

It shares the library CLI's handling of errors and output (:func:`flexarm.cli.main`).
"""

from __future__ import annotations

import argparse
import sys

from flexarm.cli import main as cli_main
from flexarm.cli.options import output_path
from flexarm.cli.output import nan_to_null, to_json
from flexarm.study.bench import format_table
from flexarm.study.bench import run as run_benchmark


def add_parser(sub) -> None:
    """Register the ``bench`` subcommand on the CLI's subparsers."""
    p = sub.add_parser("bench", help="benchmark against OpenSeesPy and scipy (timings vary)")
    p.add_argument("--quick", action="store_true", help="a shorter run (under ~20 s)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("--output", help="also write the JSON to this file")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the benchmark (full, or ``--quick``); print a table or the JSON, and save it.

    The JSON is strict: a measurement that failed (NaN, e.g. a peer solver's omega1) is null.
    """
    out = getattr(args, "out", None) or sys.stdout
    if args.output is not None:  # before the 20-45 s run, not after it
        output_path("--output", args.output)
    result = run_benchmark("quick" if args.quick else "full", progress=not args.json)
    text = to_json(nan_to_null(result), indent=1)
    if args.output is not None:
        with open(args.output, "w") as fh:
            fh.write(text + "\n")
    print(text if args.json else format_table(result), file=out)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark command line; return the exit status as :func:`flexarm.cli.main`."""
    argv = sys.argv[1:] if argv is None else list(argv)
    return cli_main(["bench", *argv], subcommands=(sys.modules[__name__],))


if __name__ == "__main__":
    sys.exit(main())
