"""`pipescan paper`: the paper's section 3.1 comparison of arc-length spacing methods."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import TYPE_CHECKING

from pipescan.errors import InputError

if TYPE_CHECKING:
    from pipescan.planning.paper import PaperComparison

__all__ = ["register", "format_table"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``paper`` sub-command to ``sub``."""
    p = sub.add_parser(
        "paper",
        help="reproduce the paper's section 3.1 comparison (equidistant, taylor, exact)",
        description=(
            "Space sweep feet d = 30 mm apart over one turn of the paper's branch weld "
            "(R1 = 0.3 m, R2 = 0.35 m, z0k = -0.8 m, gamma = 0, N = 6 mm) by each method and "
            "measure the true segment lengths. Our figures are printed beside the paper's."
        ),
    )
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.add_argument(
        "--plot", metavar="FILE.png", type=Path, help="write a figure of the per-segment errors"
    )
    p.set_defaults(func=_run)


def _fmt(value: float | None, spec: str) -> str:
    if value is None:
        return "-"
    return format(value, spec)


def format_table(comparison: PaperComparison) -> str:
    """The comparison as a plain-text table (our figures beside the paper's printed ones)."""
    from pipescan.planning.paper import PAPER_PRINTED

    c = comparison.case
    lines = [
        f"Paper section 3.1: branch weld R1 = {c.r1:g} m, R2 = {c.r2:g} m, "
        f"z0k = {c.z0k:g} m, gamma = {c.gamma:g} rad;",
        f"d = {c.d * 1e3:g} mm, N = {c.resolution * 1e3:g} mm, one turn from "
        f"phi_start = {c.phi_start:g} rad (full segments only).",
        "",
        "{:<12} {:>8} {:>11} {:>7} {:>11} {:>6} {:>10} {:>11} {:>10} {:>8} {:>11}".format(
            "method",
            "segments",
            "e_abs[mm]",
            "paper",
            "e_rel[%]",
            "paper",
            "std[mm]",
            "var[mm^2]",
            "range[mm]",
            "'Var'",
            "closing[mm]",
        ),
    ]
    for r in comparison.results:
        p = PAPER_PRINTED[r.method]
        lines.append(
            "{:<12} {:>8d} {:>11} {:>7} {:>11} {:>6} {:>10} {:>11} {:>10} {:>8} {:>11}".format(
                r.method.value,
                r.segments,
                _fmt(r.e_abs_mm, ".4g"),
                _fmt(p.e_abs_mm, "g"),
                _fmt(r.e_rel_pct, ".4g"),
                _fmt(p.e_rel_pct, "g"),
                _fmt(r.std_mm, ".4g"),
                _fmt(r.var_mm2, ".4g"),
                _fmt(r.range_mm, ".4g"),
                _fmt(p.spread_mm, "g"),
                _fmt(r.closing_gap_mm, ".4g"),
            )
        )
    lines += [
        "",
        "'Var' is the spread the paper labels Var(d_i*) and prints in mm; std, var and range are",
        "ours, population statistics of the full segment lengths d_i*.",
    ]
    return "\n".join(lines)


def _shown(path: Path) -> str:
    text = str(path)
    return repr(text if len(text) <= 80 else text[:37] + "[...]" + text[-38:])


def _check_plot(plot: Path) -> None:
    """Refuse a ``--plot`` target that cannot be written, before the comparison runs."""
    from pipescan.io.atomic import check_replaceable_file

    if plot.suffix.lower() != ".png":
        raise InputError(f"--plot must name a .png file, got {_shown(plot)}")
    try:
        exists = plot.parent.is_dir()
    except OSError as exc:
        raise InputError(f"--plot {_shown(plot)}: {exc.strerror or exc}") from None
    if not exists:
        raise InputError(f"--plot: directory {_shown(plot.parent)} does not exist")
    if len(os.fsencode(plot.name)) > 200:
        raise InputError(f"--plot {_shown(plot)}: the name is too long (at most 200 bytes)")
    if not os.access(plot.parent, os.W_OK | os.X_OK):
        raise InputError(f"--plot: directory {_shown(plot.parent)} is not writable")
    try:
        check_replaceable_file(plot)
    except InputError as exc:
        raise InputError(f"--plot {exc}") from None


def _run(args: argparse.Namespace) -> int:
    from pipescan.planning.paper import compare_spacing_methods

    if args.plot is not None:
        _check_plot(args.plot)
    comparison = compare_spacing_methods()
    if args.plot is not None:
        from pipescan.plotting.paper import write_paper_figure

        try:
            write_paper_figure(comparison, args.plot)
        except OSError as exc:
            raise InputError(f"--plot {_shown(args.plot)}: cannot write it: "
                             f"{exc.strerror or exc}") from None  # fmt: skip
    if args.json:
        print(json.dumps(comparison.to_dict(), indent=2, allow_nan=False))
    else:
        print(format_table(comparison))
        if args.plot is not None:
            print(f"\nwrote {args.plot}")
    return 0
