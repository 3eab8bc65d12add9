"""`pipescan` sub-command ``urdf``: write the manipulator of a config as a URDF file."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from pipescan.errors import InputError

__all__ = ["register"]


def _run(args: argparse.Namespace) -> int:
    from pipescan.io.config import load_config
    from pipescan.io.urdf import urdf_from_design, write_urdf

    out = None if args.output == "-" else _checked_output(args.output)
    manipulator = load_config(args.config).manipulator
    try:
        text = urdf_from_design(manipulator.design, manipulator.limits, name=args.name)
    except InputError as exc:
        if str(exc).startswith("name = "):
            raise InputError(f"--{exc}") from None  # the option that gave it
        raise
    if out is None:
        sys.stdout.write(text)
        return 0
    try:
        write_urdf(manipulator, out, name=args.name)
    except OSError as exc:
        raise InputError(f"-o {_shown(out)}: cannot write it: {exc.strerror or exc}") from None
    print(f"wrote {out}")
    return 0


def _shown(path: Path | str) -> str:
    text = str(path)
    return repr(text if len(text) <= 80 else text[:37] + "[...]" + text[-38:])


def _checked_output(option: str) -> Path:
    """The ``-o`` file, refused before anything is computed if it cannot be written."""
    from pipescan.io.atomic import check_replaceable_file

    if option == "":
        raise InputError("-o '': must name a file ('-' for stdout)")
    out = Path(option)
    try:
        parent_ok = out.parent.is_dir()
        name_max = os.pathconf(out.parent, "PC_NAME_MAX") if parent_ok else 255
    except (OSError, ValueError) as exc:
        raise InputError(f"-o {_shown(out)}: {getattr(exc, 'strerror', None) or exc}") from None
    if not parent_ok:
        raise InputError(f"-o {_shown(out)}: directory {_shown(out.parent)} does not exist")
    if len(os.fsencode(out.name)) > name_max - 40:  # room for the temporary name beside it
        raise InputError(f"-o {_shown(out)}: the name is too long (at most {name_max - 40} "
                         "bytes here)")  # fmt: skip
    if not os.access(out.parent, os.W_OK | os.X_OK):
        raise InputError(f"-o {_shown(out)}: directory {_shown(out.parent)} is not writable")
    try:
        check_replaceable_file(out)
    except InputError as exc:
        raise InputError(f"-o {exc}") from None
    return out


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``urdf`` sub-command to ``sub``."""
    p = sub.add_parser(
        "urdf",
        help="write the manipulator (design and joint limits) as a URDF file",
        description=(
            "Write a URDF model of the manipulator of CONFIG (built-in default without one): "
            "joints theta1, theta2, d3, theta4 with their position and velocity limits, and a "
            "fixed frame named 'transducer' at the transducer point."
        ),
    )
    p.add_argument("config", nargs="?", metavar="CONFIG", help="plan config (TOML)")
    p.add_argument(
        "-o", "--output", required=True, metavar="FILE", help="output file ('-': stdout)"
    )
    p.add_argument("--name", default="pipescan_rrpr", help="robot name (default: %(default)s)")
    p.set_defaults(func=_run)
