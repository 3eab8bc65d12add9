"""`pipescan` sub-commands ``fk`` and ``ik``: the geometric models on one pose.

``pipescan fk Q1 Q2 Q3 Q4`` prints the pose of a configuration ``theta1 [rad], theta2 [rad],
d3 [m], theta4 [rad]``; ``pipescan ik X Y Z PHI`` prints the configuration of a pose
``X, Y, Z [m], phi [rad]`` on one branch (``--branch SV SD``, default ``1 1``) or on all four
(``--all``). Revolute angles of ``ik`` are the ``2 pi``-equivalents nearest the home
configuration (the home of ``--config CONFIG``, else the default home) among those within the
joint's limits, if any. Both print the singularity margins and whether the joint limits hold;
``--json`` prints the same as one JSON object. An angle may be written ``pi`` or as an
expression of numbers and ``pi`` (``pi/2``, ``-3*pi/4``); with ``--deg`` every angle, in and
out, is in degrees (``d3`` and the position stay in metres). ``ik`` exits 1, naming the limit
each branch breaks, when no solution it reports lies within the joint limits. Bad input: one
line on stderr, exit 2.

Start-up: building the parser imports nothing but the standard library; a command imports
numpy and the kinematics when it runs, and the config layer only with ``--config``.
"""

from __future__ import annotations

import argparse
import ast
import json
import math
import re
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


_ARITHMETIC = (ast.Expression, ast.Constant, ast.BinOp, ast.UnaryOp, ast.Name, ast.Load,
               ast.Add, ast.Sub, ast.Mult, ast.Div, ast.USub, ast.UAdd)  # fmt: skip


def _pi_expression(text: str) -> float | None:
    """The value of ``text`` if it is arithmetic (``+ - * /``) of numbers and ``pi``, else None."""
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError:
        return None
    for node in ast.walk(tree):
        if not isinstance(node, _ARITHMETIC):
            return None
        if isinstance(node, ast.Name) and node.id != "pi":
            return None
        if isinstance(node, ast.Constant) and type(node.value) not in (int, float):
            return None
    try:
        value = eval(compile(tree, "<angle>", "eval"), {"__builtins__": {}}, {"pi": math.pi})
    except (ZeroDivisionError, OverflowError):
        return None
    return float(value)


def _number(name: str, text: str, unit: str, degrees: bool) -> float:
    """A positional argument as a finite number in its unit (an angle: radians, or degrees
    with ``--deg``); an angle in radians may be written with ``pi``."""
    try:
        value = float(text)
    except ValueError:
        value = None
    if value is None and unit == "rad" and not degrees:
        value = _pi_expression(text)
    if value is None:
        if unit != "rad":
            how = "a number in metres"
        elif degrees:
            how = "a number of degrees (with --deg angles are degrees: 180, not pi)"
        else:
            how = "a number of radians, pi, or arithmetic of them such as pi/2 or -3*pi/4"
        raise InputError(f"{name} = {text!r}: not a number; write {how}")
    return _finite(name, value)


def _fmt(value: float, unit: str, degrees: bool = False) -> str:
    value = round(float(value), 12) + 0.0  # no "-0.000000000"
    if unit == "rad" and degrees:
        return f"{math.degrees(value): .9f} deg ({value: .9f} rad)"
    if unit == "rad":
        return f"{value: .9f} rad ({math.degrees(value): .4f} deg)"
    return f"{value: .9f} m"


def _limit_report(manipulator: Manipulator, q: Sequence[float], degrees: bool) -> list[str]:
    """The joints outside their position range, each with its value and range (revolute
    joints in degrees with ``degrees``)."""
    from pipescan.kinematics import JOINT_NAMES

    lim = manipulator.limits
    out = []
    for j, name in enumerate(JOINT_NAMES):
        lo, hi, v = lim.position_min[j], lim.position_max[j], q[j]
        if lo <= v <= hi:
            continue
        if degrees and _JOINT_UNITS[j] == "rad":
            lo, hi, v = math.degrees(lo), math.degrees(hi), math.degrees(v)
            out.append(f"{name} = {v:.6g} deg outside [{lo:.6g}, {hi:.6g}] deg")
        else:
            out.append(f"{name} = {v:.6g} outside [{lo:g}, {hi:g}]")
    return out


def _within_limits(manipulator: Manipulator, q: NDArray[np.float64], home: Home) -> None:
    """Turn each revolute angle of ``q`` outside its limits by whole turns into them, to the
    equivalent nearest ``home``, where one lies within them (in place)."""
    lim = manipulator.limits
    for j in (0, 1, 3):
        lo, hi = lim.position_min[j], lim.position_max[j]
        if lo <= q[j] <= hi:
            continue
        turns = [k for k in range(math.ceil((lo - q[j]) / math.tau),
                                  math.floor((hi - q[j]) / math.tau) + 1)]  # fmt: skip
        if turns:
            q[j] = min((q[j] + k * math.tau for k in turns), key=lambda v: abs(v - home[j]))


def _describe(
    manipulator: Manipulator, q: NDArray[np.float64], degrees: bool = False
) -> Configuration:
    """Everything the commands report about one configuration ``q`` (shape ``(4,)``; the
    limit violations' angles in degrees with ``degrees``)."""
    from pipescan.kinematics import JOINT_NAMES, TASK_NAMES, SingularityType, classify
    from pipescan.kinematics.singularity import joint_margins

    x = manipulator.forward(q)
    d3m, rhom = joint_margins(manipulator.design, q)
    kind = SingularityType(int(classify(manipulator.design, q)))
    outside = _limit_report(manipulator, [float(v) for v in q], degrees)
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


def _print_values(
    values: Mapping[str, float], units: Sequence[str], degrees: bool, indent: str = "  "
) -> None:
    for (name, value), unit in zip(values.items(), units, strict=True):
        print(f"{indent}{name:<7}= {_fmt(value, unit, degrees)}")


def _in_degrees(values: Mapping[str, float], units: Sequence[str]) -> dict[str, float]:
    """``values`` with every angle in degrees."""
    return {
        name: math.degrees(v) + 0.0 if unit == "rad" else v
        for (name, v), unit in zip(values.items(), units, strict=True)
    }


def _as_json(info: Configuration, degrees: bool) -> Configuration:
    """``info`` as ``--json`` prints it: with ``--deg`` its angles in degrees."""
    if not degrees:
        return info
    out = dict(info)
    out["q"] = _in_degrees(info["q"], _JOINT_UNITS)
    out["x"] = _in_degrees(info["x"], _TASK_UNITS)
    return out  # type: ignore[return-value]


def _print_status(info: Configuration, indent: str = "  ") -> None:
    print(
        f"{indent}singularity: {info['singularity']} "
        f"(|d3| = {info['d3_margin_m']:.6g} m, |rho| = {info['rho_margin_m']:.6g} m)"
    )
    if info["within_limits"]:
        print(f"{indent}joint limits: within")
    else:
        print(f"{indent}joint limits: outside ({'; '.join(info['limit_violations'])})")


def _arguments(args: argparse.Namespace, names: Sequence[str], units: Sequence[str]) -> list[float]:
    """The four positional numbers of a command, each finite, its angles in radians."""
    given = vars(args)
    values = [_number(n, given[n], u, args.deg) for n, u in zip(names, units, strict=True)]
    if args.deg:
        values = [math.radians(v) if u == "rad" else v for v, u in zip(values, units, strict=True)]
    return values


def _run_fk(args: argparse.Namespace) -> int:
    import numpy as np

    manipulator, _ = _manipulator(args.config)
    q = np.array(_arguments(args, ("Q1", "Q2", "Q3", "Q4"), _JOINT_UNITS))
    info = _describe(manipulator, q, args.deg)
    unit = "deg" if args.deg else "rad"
    if args.json:
        print(json.dumps({"command": "fk", "angle_unit": unit, **_as_json(info, args.deg)},
                         indent=2))  # fmt: skip
        return 0
    print("configuration q:")
    _print_values(info["q"], _JOINT_UNITS, args.deg)
    print("pose x (transducer point in F0, pitch in the arm plane):")
    _print_values(info["x"], _TASK_UNITS, args.deg)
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
    for q in qs:
        _within_limits(manipulator, q, home)
    return [
        Solution(branch=list(b), **_describe(manipulator, q, args.deg))
        for b, q in zip(branches, qs, strict=True)
    ]


def _run_ik(args: argparse.Namespace) -> int:
    import numpy as np

    manipulator, home = _manipulator(args.config)
    x = np.array(_arguments(args, ("X", "Y", "Z", "PHI"), _TASK_UNITS))
    solutions = _solve(manipulator, x, home, args)
    pose = dict(zip(("X", "Y", "Z", "phi"), (float(v) for v in x), strict=True))
    within = any(sol["within_limits"] for sol in solutions)
    code = 0 if within else 1
    if args.json:
        shown = [
            Solution(branch=sol["branch"], **_as_json(_configuration(sol), args.deg))
            for sol in solutions
        ]
        print(json.dumps({
            "command": "ik", "angle_unit": "deg" if args.deg else "rad",
            "x": _in_degrees(pose, _TASK_UNITS) if args.deg else pose,
            "within_limits": within, "solutions": shown,
        }, indent=2))  # fmt: skip
        return code
    print("pose x:")
    _print_values(pose, _TASK_UNITS, args.deg)
    unit = "deg" if args.deg else "rad"
    near = ", ".join("-" if j == 2 else f"{_home_angle(v, args.deg):.6g}"
                     for j, v in enumerate(home))  # fmt: skip
    print(f"revolute angles: the 2 pi-equivalents nearest home ({near}) [{unit}], "
          "within the joint limits where one is")  # fmt: skip
    for sol in solutions:
        sv, sd = sol["branch"]
        real = "  (the real manipulator)" if (sv, sd) == (1, 1) else ""
        print(f"branch (sV, sd) = ({sv:+d}, {sd:+d}){real}:")
        _print_values(sol["q"], _JOINT_UNITS, args.deg)
        _print_status(sol)
    if not within:
        broken = "; ".join(
            f"({s['branch'][0]:+d}, {s['branch'][1]:+d}) {', '.join(s['limit_violations'])}"
            for s in solutions
        )
        print(f"no solution within the joint limits: {broken}")
    return code


def _home_angle(value: float, degrees: bool) -> float:
    return math.degrees(value) if degrees else value


def _configuration(sol: Solution) -> Configuration:
    """A solution's configuration report, without its branch."""
    return Configuration(**{k: v for k, v in sol.items() if k != "branch"})  # type: ignore[typeddict-item]


def _sign(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not +1 or -1") from None
    if value not in (1, -1):
        raise argparse.ArgumentTypeError(f"{text!r} is not +1 or -1")
    return value


_DEG_HELP = "angles in and out in degrees (d3 and X, Y, Z stay in metres)"


def _takes_negative_expressions(parser: argparse.ArgumentParser) -> None:
    """Let ``parser`` take ``-pi/2`` as a positional argument, as it takes ``-1.5``.

    argparse tells a negative number from an option by this pattern (the parser has no option
    that looks like a negative number, so every such word is a value).
    """
    parser._negative_number_matcher = re.compile(r"^-(\d|\.\d|\(|pi\b)")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``fk`` and ``ik`` sub-commands to ``sub``."""
    fk = sub.add_parser(
        "fk",
        help="direct geometric model: pose of a joint configuration",
        description=(
            "Print the pose X, Y, Z [m], phi [rad] of the configuration theta1 [rad], "
            "theta2 [rad], d3 [m], theta4 [rad], with its singularity margins. An angle may be "
            "written with pi (pi/2, -3*pi/4); --deg takes and prints angles in degrees."
        ),
    )
    for name, what in zip(("Q1", "Q2", "Q3", "Q4"), _JOINT_HELP, strict=True):
        fk.add_argument(name, help=what)
    fk.add_argument("--json", action="store_true", help="print one JSON object")
    fk.add_argument("--deg", action="store_true", help=_DEG_HELP)
    _takes_negative_expressions(fk)
    fk.add_argument("--config", metavar="CONFIG", help="take the manipulator from a config")
    fk.set_defaults(func=_run_fk)

    ik = sub.add_parser(
        "ik",
        help="inverse geometric model: joint configuration of a pose",
        description=(
            "Print the configuration theta1, theta2 [rad], d3 [m], theta4 [rad] of the pose "
            "X, Y, Z [m], phi [rad] on branch (sV, sd) (default 1 1, the real manipulator) or "
            "on all four; revolute angles nearest the home configuration, within the joint "
            "limits where one is. An angle may be written with pi (pi/2, -3*pi/4); --deg takes "
            "and prints angles in degrees. Exit 1 if no solution lies within the joint limits."
        ),
    )
    for name, what in zip(("X", "Y", "Z", "PHI"), _TASK_HELP, strict=True):
        ik.add_argument(name, help=what)
    ik.add_argument("--deg", action="store_true", help=_DEG_HELP)
    _takes_negative_expressions(ik)
    ik.add_argument("--all", action="store_true", help="all four branches")
    ik.add_argument(
        "--branch", nargs=2, type=_sign, metavar=("SV", "SD"), help="branch signs, each +1 or -1"
    )
    ik.add_argument("--json", action="store_true", help="print one JSON object")
    ik.add_argument("--config", metavar="CONFIG", help="take the manipulator from a config")
    ik.set_defaults(func=_run_ik)
