"""`pipescan` sub-command ``urdf``: write the manipulator of a config as a URDF file."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pipescan.errors import InputError

__all__ = ["register"]


def _run(args: argparse.Namespace) -> int:
    from pipescan.io.config import load_config
    from pipescan.io.urdf import urdf_from_design, write_urdf

    manipulator = load_config(args.config).manipulator
    if args.output == "-":
        sys.stdout.write(urdf_from_design(manipulator.design, manipulator.limits, name=args.name))
        return 0
    out = Path(args.output)
    if not out.parent.is_dir():
        raise InputError(f"-o: directory {str(out.parent)!r} of {str(out)!r} does not exist")
    write_urdf(manipulator, out, name=args.name)
    print(f"wrote {out}")
    return 0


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
