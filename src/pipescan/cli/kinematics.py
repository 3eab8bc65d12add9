"""`pipescan` sub-commands ``fk`` and ``ik``: the geometric models on one pose.

``pipescan fk Q1 Q2 Q3 Q4`` prints the pose of a configuration ``theta1 [rad], theta2 [rad],
d3 [m], theta4 [rad]``; ``pipescan ik X Y Z PHI`` prints the configuration of a pose
``X, Y, Z [m], phi [rad]`` on one branch (``--branch SV SD``, default ``1 1``) or on all four
(``--all``). Revolute angles of ``ik`` are the ``2 pi``-equivalents nearest the home
configuration (the home of ``--config CONFIG``, else the default home). Both print the
singularity margins and whether the joint limits hold; ``--json`` prints the same as one JSON
object. Bad input: one line on stderr, exit 2.

Start-up: building the parser imports nothing but the standard library; a command imports
numpy and the kinematics when it runs, and the config layer only with ``--config``.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, TypedDict

from pipescan.errors import InputError

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from pipescan.kinematics import Manipulator

__all__ = ["register"]

_JOINT_UNITS = ("rad", "rad", "m", "rad")
_TASK_UNITS = ("m", "m", "m", "rad")
_JOINT_HELP = ("theta1 [rad]", "theta2 [rad]", "d3 [m]", "theta4 [rad]")
_TASK_HELP = ("X [m]", "Y [m]", "Z [m]", "phi [rad]")

Home = tuple[float, float, float, float]


class Configuration(TypedDict):
    """What the commands report about one configuration (the JSON object's fields)."""

    q: dict[str, float]
    x: dict[str, float]
    transducer_axis: list[float]
    singularity: str
    d3_margin_m: float
    rho_margin_m: float
    within_limits: bool
    limit_violations: list[str]


class Solution(Configuration):
    """One inverse solution: its branch signs ``[sV, sd]`` and its configuration report."""

    branch: list[int]


def _manipulator(config: str | None) -> tuple[Manipulator, Home]:
    """The manipulator and home configuration of ``config`` (None = the built-in default)."""
    if config is None:
        from pipescan.kinematics import DEFAULT_HOME, Manipulator

        return Manipulator.default(), DEFAULT_HOME
    from pipescan.io.config import load_config

    loaded = load_config(config)
    h = tuple(float(v) for v in loaded.motion.home)
    return loaded.manipulator, (h[0], h[1], h[2], h[3])


def _finite(name: str, value: float) -> float:
    if not math.isfinite(value):
        raise InputError(f"{name} = {value!r}: must be finite")
    return value


def _fmt(value: float, unit: str) -> str:
    value = round(float(value), 12) + 0.0  # no "-0.000000000"
    if unit == "rad":
        return f"{value: .9f} rad ({math.degrees(value): .4f} deg)"
    return f"{value: .9f} m"


def _limit_report(manipulator: Manipulator, q: Sequence[float]) -> list[str]:
    """Names of the joints outside their position range."""
    from pipescan.kinematics import JOINT_NAMES

    lim = manipulator.limits
    return [
        f"{name} = {q[j]:.6g} outside [{lim.position_min[j]:g}, {lim.position_max[j]:g}]"
        for j, name in enumerate(JOINT_NAMES)
        if not lim.position_min[j] <= q[j] <= lim.position_max[j]
    ]


def _describe(manipulator: Manipulator, q: NDArray[np.float64]) -> Configuration:
    """Everything the commands report about one configuration ``q`` (shape ``(4,)``)."""
    from pipescan.kinematics import JOINT_NAMES, TASK_NAMES, SingularityType, classify
    from pipescan.kinematics.singularity import joint_margins

    x = manipulator.forward(q)
    d3m, rhom = joint_margins(manipulator.design, q)
    kind = SingularityType(int(classify(manipulator.design, q)))
    outside = _limit_report(manipulator, [float(v) for v in q])
    return {
        # "+ 0.0" turns a negative zero into 0.0 in the printed and JSON output
        "q": {name: float(v) + 0.0 for name, v in zip(JOINT_NAMES, q, strict=True)},
        "x": {name: float(v) + 0.0 for name, v in zip(TASK_NAMES, x, strict=True)},
        "transducer_axis": [float(v) + 0.0 for v in manipulator.transducer_axis(q)],
        "singularity": kind.name.lower(),
        "d3_margin_m": float(d3m),
        "rho_margin_m": float(rhom),
        "within_limits": not outside,
        "limit_violations": outside,
    }


def _print_values(values: Mapping[str, float], units: Sequence[str], indent: str = "  ") -> None:
    for (name, value), unit in zip(values.items(), units, strict=True):
        print(f"{indent}{name:<7}= {_fmt(value, unit)}")


def _print_status(info: Configuration, indent: str = "  ") -> None:
    print(
        f"{indent}singularity: {info['singularity']} "
        f"(|d3| = {info['d3_margin_m']:.6g} m, |rho| = {info['rho_margin_m']:.6g} m)"
    )
    if info["within_limits"]:
        print(f"{indent}joint limits: within")
    else:
        print(f"{indent}joint limits: outside ({'; '.join(info['limit_violations'])})")


def _arguments(args: argparse.Namespace, names: Sequence[str]) -> list[float]:
    """The four positional numbers of a command, each finite."""
    given = vars(args)
    return [_finite(n, float(given[n])) for n in names]


def _run_fk(args: argparse.Namespace) -> int:
    import numpy as np

    manipulator, _ = _manipulator(args.config)
    q = np.array(_arguments(args, ("Q1", "Q2", "Q3", "Q4")))
    info = _describe(manipulator, q)
    if args.json:
        print(json.dumps({"command": "fk", **info}, indent=2))
        return 0
    print("configuration q:")
    _print_values(info["q"], _JOINT_UNITS)
    print("pose x (transducer point in F0, pitch in the arm plane):")
    _print_values(info["x"], _TASK_UNITS)
    ax = info["transducer_axis"]
    print(
        "  x_e    = [" + ", ".join(f"{round(v, 6) + 0.0: .6f}" for v in ax) + "] (transducer axis)"
    )
    _print_status(info)
    return 0


def _solve(
    manipulator: Manipulator, x: NDArray[np.float64], home: Home, args: argparse.Namespace
) -> list[Solution]:
    """The inverse solutions ``ik`` reports: every branch with ``--all``, else one."""
    from pipescan.kinematics import BRANCHES

    if args.branch is not None and args.all:
        raise InputError("--branch and --all: give one of them, not both")
    if args.all:
        branches = list(BRANCHES)
        qs = manipulator.inverse_all(x, near=home)
    else:
        sv, sd = args.branch if args.branch is not None else (1, 1)
        branches = [(sv, sd)]
        qs = manipulator.inverse(x, branch=(sv, sd), near=home)[None, :]
    return [
        Solution(branch=list(b), **_describe(manipulator, q))
        for b, q in zip(branches, qs, strict=True)
    ]


def _run_ik(args: argparse.Namespace) -> int:
    import numpy as np

    manipulator, home = _manipulator(args.config)
    x = np.array(_arguments(args, ("X", "Y", "Z", "PHI")))
    solutions = _solve(manipulator, x, home, args)
    pose = dict(zip(("X", "Y", "Z", "phi"), (float(v) for v in x), strict=True))
    if args.json:
        print(json.dumps({"command": "ik", "x": pose, "solutions": solutions}, indent=2))
        return 0
    print("pose x:")
    _print_values(pose, _TASK_UNITS)
    near = ", ".join("-" if j == 2 else f"{v:.6g}" for j, v in enumerate(home))
    print(f"revolute angles: the 2 pi-equivalents nearest home ({near}) [rad]")
    for sol in solutions:
        sv, sd = sol["branch"]
        real = "  (the real manipulator)" if (sv, sd) == (1, 1) else ""
        print(f"branch (sV, sd) = ({sv:+d}, {sd:+d}){real}:")
        _print_values(sol["q"], _JOINT_UNITS)
        _print_status(sol)
    return 0


def _sign(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not +1 or -1") from None
    if value not in (1, -1):
        raise argparse.ArgumentTypeError(f"{text!r} is not +1 or -1")
    return value


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``fk`` and ``ik`` sub-commands to ``sub``."""
    fk = sub.add_parser(
        "fk",
        help="direct geometric model: pose of a joint configuration",
        description=(
            "Print the pose X, Y, Z [m], phi [rad] of the configuration theta1 [rad], "
            "theta2 [rad], d3 [m], theta4 [rad], with its singularity margins."
        ),
    )
    for name, what in zip(("Q1", "Q2", "Q3", "Q4"), _JOINT_HELP, strict=True):
        fk.add_argument(name, type=float, help=what)
    fk.add_argument("--json", action="store_true", help="print one JSON object")
    fk.add_argument("--config", metavar="CONFIG", help="take the manipulator from a config")
    fk.set_defaults(func=_run_fk)

    ik = sub.add_parser(
        "ik",
        help="inverse geometric model: joint configuration of a pose",
        description=(
            "Print the configuration theta1, theta2 [rad], d3 [m], theta4 [rad] of the pose "
            "X, Y, Z [m], phi [rad] on branch (sV, sd) (default 1 1, the real manipulator) or "
            "on all four; revolute angles nearest the home configuration."
        ),
    )
    for name, what in zip(("X", "Y", "Z", "PHI"), _TASK_HELP, strict=True):
        ik.add_argument(name, type=float, help=what)
    ik.add_argument("--all", action="store_true", help="all four branches")
    ik.add_argument(
        "--branch", nargs=2, type=_sign, metavar=("SV", "SD"), help="branch signs, each +1 or -1"
    )
    ik.add_argument("--json", action="store_true", help="print one JSON object")
    ik.add_argument("--config", metavar="CONFIG", help="take the manipulator from a config")
    ik.set_defaults(func=_run_ik)
