"""The ``pipescan`` command line.

One module per group of sub-commands; each exposes ``register(subparsers)``, which adds its
sub-commands and sets ``func`` (a callable ``args -> exit code``) on each. To add a command,
add a module here and list it in ``_COMMAND_MODULES``. A command module imports only the
standard library at module level (building the parser must stay cheap: ``pipescan --help``
loads neither numpy nor the config layer); its ``func`` imports what the command needs.

Exit codes: 0 success (a plan that passes every check), 1 a plan computed but violating a
check, 2 bad input (one line on stderr, no traceback).
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
from collections.abc import Sequence
from typing import NoReturn

from pipescan.errors import PipescanError

__all__ = ["main", "build_parser"]

_COMMAND_MODULES = (
    "pipescan.cli.batch",  # batch
    "pipescan.cli.kinematics",  # fk, ik
    "pipescan.cli.paper",  # paper
    "pipescan.cli.plan",  # plan, example-config
    "pipescan.cli.urdf",  # urdf
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2, as for any bad input
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every sub-command registered."""
    from pipescan.version import __version__

    parser = _Parser(
        prog="pipescan",
        description="Plan ultrasonic scans of pipe welds for a 4-DoF RRPR manipulator.",
    )
    parser.add_argument("--version", action="version", version=f"pipescan {__version__}")
    parser.set_defaults(func=None)  # a sub-command sets its own
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in _COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


class _Terminated(BaseException):
    """SIGTERM, raised where the process is, so that every ``finally`` and staging clean-up
    runs as for Ctrl-C (a killed CI job, ``timeout``, systemd stopping a service)."""


def _on_sigterm(signum: int, frame: object) -> NoReturn:
    raise _Terminated


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the process exit code."""
    try:
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    except ValueError:  # not the main thread: leave the signal to whoever owns it
        return _main(argv)
    try:
        return _main(argv)
    finally:
        signal.signal(signal.SIGTERM, previous)


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.func is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        code = int(args.func(args))
        sys.stdout.flush()  # a closed pipe shows here, not in Python's exit
        return code
    except PipescanError as exc:
        print(f"pipescan: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pipescan: interrupted", file=sys.stderr)
        return 130
    except _Terminated:
        print("pipescan: terminated", file=sys.stderr)
        return 143  # 128 + SIGTERM, as a shell reports it
    except BrokenPipeError:  # the reader of stdout went away (``pipescan ik ... | head``)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes stdout
        return 141  # 128 + SIGPIPE, as a shell reports it
