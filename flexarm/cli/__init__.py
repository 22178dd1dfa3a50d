"""The command-line interface: ``python -m flexarm modal|simulate ...``.

One module per subcommand (:mod:`.modal`, :mod:`.simulate`), each with
``add_parser(sub)`` and ``run(args)``, which writes its output to ``args.out``; the model and
mesh options they share, ``--config robot.json`` included, are in :mod:`.options`; what reaches
stdout and stderr is in :mod:`.output`.

:func:`main` is the one handler of every outcome:

* success: the command's output, and nothing else, on stdout (third-party chatter is silenced
  at the file-descriptor level; ``--json`` is strict JSON); exit status 0;
* an expected error (:data:`EXPECTED`: a bad option, value, config file or combination, a
  solver check that fails, a missing optional dependency): one line on stderr,
  ``flexarm: error: ...``, naming the parameter and what is allowed; exit status 2;
* any other exception: one line, ``flexarm: internal error: <Type>: <message> (please report;
  --debug shows the traceback)``; exit status 1;
* Ctrl-C: exit status 130, no traceback;
* a warning (e.g. :class:`~flexarm.results.AccuracyWarning`,
  :class:`~flexarm.motion.SmallDeflectionWarning`): one line on stderr,
  ``flexarm: warning: ...``, the result still printed on stdout.

``--debug`` (before or after the subcommand) re-raises instead and copies the silenced chatter
to stderr.
"""

from __future__ import annotations

import argparse
import sys
import warnings

import numpy as np

from ..eigen import SingularStiffnessError
from ..references.errors import ReferenceSolverError
from ..results import SolverCheckError
from . import modal, simulate
from .options import CLIError
from .output import NonFiniteResult, one_line, quiet_stdout

SUBCOMMANDS = (modal, simulate)
#: Exceptions that are the user's input or environment, reported as ``flexarm: error:``
#: with exit status 2 (ConfigError is a ValueError; SolverCheckError and
#: SingularStiffnessError are LinAlgErrors; MemoryError: the memory guard of
#: :func:`flexarm.modal`, which refuses before allocating; ReferenceSolverError: a reference
#: solver that cannot answer this input; OSError: a file that cannot be read or written, a
#: missing executable; ImportError: a missing optional dependency, with its install hint).
EXPECTED: tuple[type[BaseException], ...] = (
    CLIError,
    ValueError,
    TypeError,
    SolverCheckError,
    SingularStiffnessError,
    np.linalg.LinAlgError,
    NonFiniteResult,
    MemoryError,
    ReferenceSolverError,
    OSError,
    ImportError,
)
DEBUG_HELP = "show the traceback of an error and the output of third-party libraries"


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        raise CLIError(message)


def build_parser(subcommands=SUBCOMMANDS) -> argparse.ArgumentParser:
    """The ``flexarm`` parser with every subcommand of ``subcommands`` and ``--debug``."""
    parser = _Parser(prog="flexarm", description="Modal analysis of flexible manipulators.")
    parser.add_argument("--debug", action="store_true", help=DEBUG_HELP)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for command in subcommands:
        command.add_parser(sub)
    for p in sub.choices.values():  # --debug after the subcommand too
        p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=DEBUG_HELP)
    return parser


def main(argv: list[str] | None = None, subcommands=SUBCOMMANDS) -> int:
    """Run the CLI; return the exit status (0, 2 for an expected error, 1 for an internal one,
    130 when interrupted). ``subcommands`` lets another entry point (the study's benchmark,
    ``python -m flexarm.study.bench``) share this one handler of every outcome."""
    argv = sys.argv[1:] if argv is None else list(argv)
    debug = "--debug" in argv
    try:
        args = build_parser(subcommands).parse_args(argv)
        debug = bool(args.debug)
        with quiet_stdout(forward=debug) as out, warnings.catch_warnings(record=True) as caught:
            args.out = out
            code = args.run(args)
        for warning in caught:  # after the run: one line each, on stderr
            _say(f"warning: {one_line(str(warning.message))}")
        sys.stdout.write(out.getvalue())
        sys.stdout.flush()
        return code
    except KeyboardInterrupt:
        if debug:
            raise
        return 130
    except EXPECTED as exc:
        if debug:
            raise
        _say(f"error: {one_line(str(exc) or type(exc).__name__)}")
        return 2
    except Exception as exc:
        if debug:
            raise
        message = one_line(str(exc), limit=200)
        _say(
            f"internal error: {type(exc).__name__}{': ' + message if message else ''} "
            "(please report; --debug shows the traceback)"
        )
        return 1


def _say(line: str) -> None:
    print(f"flexarm: {line}", file=sys.stderr)


__all__ = ["EXPECTED", "CLIError", "build_parser", "main"]
