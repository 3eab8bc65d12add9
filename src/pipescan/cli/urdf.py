"""`pipescan` sub-command ``urdf``: write the manipulator of a config as a URDF file.

``pipescan urdf [CONFIG] -o FILE [--name NAME] [--side SIDE]``: the joints and limits, and the
collision geometry of the config's bodies, the holder box at the probe's mount on ``SIDE`` (the
config's first scanned side by default) as a plan of the config mounts it there
(:func:`pipescan.planning.mounts.planned_mounts`).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from pipescan.errors import InputError, short_repr

if TYPE_CHECKING:
    from pipescan.planning.arm_clearance import ArmClearance
    from pipescan.planning.plan_config import PlanConfig

__all__ = ["register"]


def _run(args: argparse.Namespace) -> int:
    from pipescan.io.atomic import atomic_write_text
    from pipescan.io.config import load_config
    from pipescan.io.urdf import urdf_from_design

    out = None if args.output == "-" else _checked_output(args.output)
    config = load_config(args.config)
    manipulator = config.manipulator
    bodies, code = _bodies(config, args.side)
    try:
        text = urdf_from_design(manipulator.design, manipulator.limits, name=args.name,
                                bodies=bodies, side=code)  # fmt: skip
    except InputError as exc:
        if str(exc).startswith("name = "):
            raise InputError(f"--{exc}") from None  # the option that gave it
        raise
    if out is None:
        sys.stdout.write(text)
        return 0
    try:
        atomic_write_text(out, text)
    except OSError as exc:
        raise InputError(f"-o {_shown(out)}: cannot write it: {exc.strerror or exc}") from None
    print(f"wrote {out}")
    return 0


def _bodies(config: PlanConfig, word: str | None) -> tuple[ArmClearance, int]:
    """The arm's bodies with the probe's mount on the side ``--side`` names (the config's first
    scanned side by default), as a plan of the config mounts it, and that side's code."""
    from pipescan.errors import ParameterError, SingularityError, UnreachableError
    from pipescan.io.config import as_config_error
    from pipescan.planning.arm_clearance import ArmClearance
    from pipescan.planning.mounts import planned_mounts
    from pipescan.planning.samples import SIDE_CODES
    from pipescan.planning.scan import scan_sides

    scanned = scan_sides(config.weld, config.scan)
    words = [s.value for s in scanned]
    if word is None:
        side = scanned[0]
    elif word in words:
        side = scanned[words.index(word)]
    else:
        raise InputError(f"--side {short_repr(word)}: must be a side the config scans "
                         f"({', '.join(words)})")  # fmt: skip
    try:
        mounts = planned_mounts(config, [side])
    except (ParameterError, UnreachableError, SingularityError) as exc:
        raise as_config_error(exc) from None
    arm = ArmClearance.build(config.manipulator.design, config.weld, config.part, config.probe,
                             config.bodies, mounts_deg=mounts)  # fmt: skip
    return arm, SIDE_CODES.index(side)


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
        help="write the manipulator (design, joint limits, collision bodies) as a URDF file",
        description=(
            "Write a URDF model of the manipulator of CONFIG (built-in default without one): "
            "joints theta1, theta2, d3, theta4 with their position and velocity limits, a "
            "fixed frame named 'transducer' at the transducer point, and the collision "
            "geometry of the arm's bodies ([bodies]): the link capsules, the clamp ring and "
            "the probe holder's box, placed at the probe's mount on one side."
        ),
    )
    p.add_argument("config", nargs="?", metavar="CONFIG", help="plan config (TOML)")
    p.add_argument(
        "-o", "--output", required=True, metavar="FILE", help="output file ('-': stdout)"
    )
    p.add_argument("--name", default="pipescan_rrpr", help="robot name (default: %(default)s)")
    p.add_argument(
        "--side", metavar="SIDE",
        help="the side whose probe mount places the holder box: one of the sides CONFIG scans "
             "(default: the first); with probe.skew_deg = \"auto\" the mount the plan picks "
             "there",
    )  # fmt: skip
    p.set_defaults(func=_run)
