"""The ``pipescan`` command line.

One module per group of sub-commands; each exposes ``register(subparsers)``, which adds its
sub-commands and sets ``func`` (a callable ``args -> exit code``) on each. To add a command,
add a module here and list it in ``_COMMAND_MODULES``. A command module imports only the
standard library at module level (building the parser must stay cheap: ``pipescan --help``
loads neither numpy nor the config layer); its ``func`` imports what the command needs.

Exit codes: 0 success (a plan that passes every check), 1 a plan computed but violating a
check, 2 bad input or an output that cannot be written (one line on stderr, no traceback),
130 interrupted (Ctrl-C), 143 terminated (``SIGTERM``). The error line is printed with its
control characters escaped and cut to :data:`MAX_LINE` characters; warnings of the numerical
libraries are kept off stderr (a result they warn about is caught by the checks).
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import warnings
from collections.abc import Sequence
from typing import NoReturn

from pipescan.errors import PipescanError

__all__ = ["main", "entry", "build_parser", "one_line", "MAX_LINE"]

#: Longest error line printed (a longer one keeps its start and its end).
MAX_LINE = 400

_COMMAND_MODULES = (
    "pipescan.cli.export",  # export
    "pipescan.cli.batch",  # batch
    "pipescan.cli.kinematics",  # fk, ik
    "pipescan.cli.paper",  # paper
    "pipescan.cli.plan",  # plan, example-config
    "pipescan.cli.reach",  # reach
    "pipescan.cli.urdf",  # urdf
)


def one_line(text: str, limit: int = MAX_LINE) -> str:
    """``text`` as one printable line: control characters escaped, at most ``limit`` long.

    A newline becomes ``\\n``, an escape ``\\x1b``; a longer text keeps its start (the key)
    and its end (the rule) around ``[...]``.
    """
    out = []
    for ch in text:
        code = ord(ch)
        if code < 0x20 or 0x7F <= code < 0xA0 or ch in "\u2028\u2029":
            out.append(ch.encode("unicode_escape").decode("ascii"))
        else:
            out.append(ch)
    line = "".join(out)
    if len(line) > limit:
        half = (limit - 5) // 2
        line = line[:half] + "[...]" + line[-(limit - 5 - half) :]
    return line


def _fail(message: str) -> None:
    sys.stderr.write(one_line(message) + "\n")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # one line, exit 2, as for any bad input
        self.exit(2, one_line(f"{self.prog}: error: {message}") + "\n")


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
    """Run the command line; returns the process exit code.

    Ctrl-C at any moment, start-up included, gives exit 130 and one line; ``SIGTERM`` 143.
    """
    try:
        try:
            previous = signal.signal(signal.SIGTERM, _on_sigterm)
        except ValueError:  # not the main thread: leave the signal to whoever owns it
            return _guarded(argv)
        try:
            return _guarded(argv)
        finally:
            signal.signal(signal.SIGTERM, previous)
    except KeyboardInterrupt:  # before or after the command's own handling
        _fail("pipescan: interrupted")
        return 130
    except _Terminated:
        _fail("pipescan: terminated")
        return 143


def entry() -> NoReturn:
    """The ``pipescan`` program: :func:`main`, then exit with its code.

    Once the outcome is known, ``SIGINT`` and ``SIGTERM`` are ignored, so that a signal while
    the interpreter shuts down neither prints a traceback nor kills the process silently.
    """
    try:
        code = main()
        _ignore_signals()
    except KeyboardInterrupt:  # between the end of the command and the line above
        _ignore_signals()
        _fail("pipescan: interrupted")
        code = 130
    except _Terminated:
        _ignore_signals()
        _fail("pipescan: terminated")
        code = 143
    raise SystemExit(code)


def _ignore_signals() -> None:
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, signal.SIG_IGN)


def _guarded(argv: Sequence[str] | None) -> int:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # numpy's overflow and invalid values
        return _main(argv)


def _usage_line(parser: argparse.ArgumentParser) -> str:
    names = [
        name
        for action in parser._actions
        if isinstance(action, argparse._SubParsersAction)
        for name in action.choices
    ]
    return f"pipescan: error: a command is required ({', '.join(names)}; see pipescan --help)"


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.func is None:
        _fail(_usage_line(parser))
        return 2
    try:
        code = int(args.func(args))
        sys.stdout.flush()  # a closed pipe shows here, not in Python's exit
        return code
    except PipescanError as exc:
        _fail(f"pipescan: error: {exc}")
        return 2
    except KeyboardInterrupt:
        _fail("pipescan: interrupted")
        return 130
    except _Terminated:
        _fail("pipescan: terminated")
        return 143
    except BrokenPipeError:  # the reader of stdout went away (``pipescan ik ... | head``)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes stdout
        return 141  # 128 + SIGPIPE, as a shell reports it
    except OSError as exc:  # a file that cannot be read or written (full disk, permissions)
        name = f" {exc.filename!s}" if exc.filename else ""
        _fail(f"pipescan: error: cannot read or write{name[:81]}: {exc.strerror or exc}")
        return 2
