"""`pipescan` sub-command ``export``: hand a plan directory to what runs it.

``pipescan export ros|pvt|nde PLAN_DIR -o OUT [--tolerance T]``: ``ros`` writes the directory
``OUT`` (JointTrajectory YAML, a rosbag2 in MCAP storage, MoveIt joint limits, controller
parameters), ``pvt`` the CSV file ``OUT`` of position-velocity-time knots, ``nde`` the
directory ``OUT`` (NDE Setup, trigger table, ``.nde`` file). Bad input -- no such directory,
not a plan, an unknown format, an output that cannot be written -- is one line on stderr, exit
2, and nothing written.
"""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["register", "FORMATS"]

#: The export formats.
FORMATS = ("ros", "pvt", "nde")


def _check_output(out: Path, *, directory: bool) -> None:
    from pipescan.errors import InputError

    existing = next(d for d in (out, *out.parents) if d.exists())
    if directory and out.exists() and not out.is_dir():
        raise InputError(f"-o {out}: is a file, not a directory")
    if not directory and out.is_dir():
        raise InputError(f"-o {out}: is a directory, not a file")
    if not directory and not out.parent.is_dir():
        raise InputError(f"-o {out}: directory {str(out.parent)!r} does not exist")
    if directory and out.is_dir() and any(out.iterdir()):
        known = {"setup.json", "triggers.csv", "scan-plan.nde", "joint_trajectory.yaml",
                 "joint_limits.yaml", "controllers.yaml", "joint_trajectory_bag"}  # fmt: skip
        strange = sorted(p.name for p in out.iterdir() if p.name not in known)
        if strange:
            raise InputError(f"-o {out}: holds {strange[0]!r}, not an export's; the output "
                             "directory is replaced whole: give a new or an empty one")  # fmt: skip
    if not existing.is_dir():
        raise InputError(f"-o {out}: {str(existing)!r} is not a directory")


def _run(args: argparse.Namespace) -> int:
    from pipescan.errors import InputError

    if args.format not in FORMATS:
        raise InputError(f"unknown export format {args.format!r} (valid: {', '.join(FORMATS)})")
    if args.tolerance is not None and not args.tolerance >= 0:
        raise InputError(f"--tolerance must be >= 0, got {args.tolerance!r}")
    out = Path(args.output)
    from pipescan.io.plan_dir import read_plan_dir

    plan = read_plan_dir(args.plan_dir)
    _check_output(out, directory=args.format != "pvt")
    tolerance = 1e-5 if args.tolerance is None else args.tolerance
    try:
        if args.format == "pvt":
            from pipescan.io.export_pvt import joint_units, parse_units, write_pvt

            units = parse_units(args.units, args.counts_per_unit)
            pvt = write_pvt(plan, out, tolerance=tolerance, units=units)
            print(f"wrote {out}: {len(pvt.knots)} knots of {pvt.samples} samples, cubic Hermite "
                  f"error <= {pvt.knots.max_error:.3g} (tolerance {tolerance:g}, rad or m); "
                  f"positions in {','.join(joint_units(units))}")  # fmt: skip
        elif args.format == "ros":
            try:
                import rosbags  # noqa: F401
            except ImportError:
                raise InputError("export ros needs the rosbags package: pip install "
                                 "'pipescan[export]'") from None  # fmt: skip
            from pipescan.io.export_ros import TOPIC, write_ros

            ros = write_ros(plan, out, tolerance=tolerance)
            print(f"wrote {out}: {len(ros.knots)} points of {ros.samples} samples, quintic "
                  f"error <= {ros.knots.max_error:.3g} (tolerance {tolerance:g}, rad or m); "
                  f"bag topic {TOPIC}")  # fmt: skip
        else:
            from pipescan.io.export_nde import write_nde

            nde = write_nde(plan, out, step=args.scan_step)
            print(f"wrote {out}: setup.json, scan-plan.nde, triggers.csv ({len(nde.triggers)} "
                  f"triggers, every {1e3 * nde.step:g} mm along the sweeps)")  # fmt: skip
    except OSError as exc:
        raise InputError(
            f"-o {out}: cannot write the export there: {exc.strerror or exc}"
        ) from None
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``export`` sub-command to ``sub``."""
    p = sub.add_parser(
        "export",
        help="export a plan for ROS 2 (ros), a motion controller (pvt) or an UT instrument (nde)",
        description=(
            "Export the plan in PLAN_DIR. ros: directory OUT with joint_trajectory.yaml, a "
            "rosbag2 (MCAP), joint_limits.yaml and controllers.yaml; pvt: CSV file OUT of "
            "knots t, q1..q4, dq1..dq4; nde: directory OUT with setup.json, triggers.csv and "
            "scan-plan.nde. Exit 2 on bad input (nothing written)."
        ),
    )
    # the format is checked when the command runs, so that an unknown one is one line, exit 2
    p.add_argument("format", metavar="FORMAT", help="ros, pvt or nde")
    p.add_argument("plan_dir", metavar="PLAN_DIR", help="a directory written by pipescan plan")
    p.add_argument("-o", "--output", required=True, metavar="OUT",
                   help="output directory (ros, nde) or CSV file (pvt)")  # fmt: skip
    p.add_argument("--tolerance", type=float, metavar="T",
                   help="largest interpolation error at any sample, rad or m (default 1e-5; "
                        "0: every sample)")  # fmt: skip
    p.add_argument("--units", metavar="ANGLE,LENGTH",
                   help="pvt: units of the table, rad|deg and m|mm (default rad,m)")  # fmt: skip
    p.add_argument(
        "--counts-per-unit",
        metavar="C[,C,C,C]",
        help="pvt: encoder counts per unit, one for all joints or one per joint",
    )
    p.add_argument("--scan-step", type=float, metavar="M",
                   help="nde: distance between triggers along a sweep [m] (default: the "
                        "plan's acquisition.scan_step, else 0.001)")  # fmt: skip
    p.set_defaults(func=_run)
