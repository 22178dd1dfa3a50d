"""The command-line interface: ``python -m flexarm modal|simulate|bench ...``.

One module per subcommand (:mod:`.modal`, :mod:`.simulate`, :mod:`.bench`), each with
``add_parser(sub)`` and ``run(args)``; the model and mesh options they share, ``--config
robot.json`` included, are in :mod:`.options`. Every error exits with status 2 and one line on
stderr, ``flexarm: error: ...``, naming the parameter and what is allowed.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from . import bench, modal, simulate
from .options import CLIError

SUBCOMMANDS = (modal, simulate, bench)


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        raise CLIError(message)


def build_parser() -> argparse.ArgumentParser:
    """The ``flexarm`` parser with every subcommand of :data:`SUBCOMMANDS`."""
    parser = _Parser(prog="flexarm", description="Modal analysis of flexible manipulators.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for command in SUBCOMMANDS:
        command.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; return the exit status."""
    try:
        args = build_parser().parse_args(argv)
        return args.run(args)
    except (CLIError, ValueError, TypeError, np.linalg.LinAlgError, OSError) as exc:
        print(f"flexarm: error: {exc}", file=sys.stderr)
        return 2


__all__ = ["CLIError", "build_parser", "main"]
