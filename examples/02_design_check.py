"""Example 2: check manipulator designs against the singular varieties along weld scans.

For a few (design, weld) pairs this walks the scan path (no timing needed: geometry only),
sets the probe orientation by the orientation rule, solves the inverse model and measures
how close the path comes to the two singular varieties of the RRPR arm:

- type 1, ``rho = 0``: in task space the cylinder ``X^2 + Y^2 = zk^2`` (paper eq. 17);
- type 2, ``d3 = 0`` (the slide fully retracted): for each orientation ``phi`` a circle
  (paper eq. 18).

It prints the smallest joint-space margins (``|d3|``, ``|rho|``) and task-space distances
against the thresholds a plan is held to, and draws the margins along the path.

Run::

    python examples/02_design_check.py [OUT_DIR]
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from pipescan.geometry.welds import BranchWeld, CircumferentialWeld, Side
from pipescan.kinematics.manipulator import Design, Manipulator
from pipescan.kinematics.singularity import (
    distance_to_type1,
    distance_to_type2,
    joint_margins,
    type2_circle_geometry,
)
from pipescan.planning.scan import build_scan
from pipescan.planning.scan_spec import Pattern, ScanSpec
from pipescan.planning.trajectory import orientation_from_normal
from pipescan.plotting.plan import save_figure

MIN_D3 = 0.05  # m, the default [checks] min_d3
MIN_RHO = 0.05  # m, the default [checks] min_rho


def _m(x: float) -> str:
    """Metres to 3 decimals, without a negative zero."""
    return f"{round(float(x), 3) + 0.0:.3f}"


def margins_along_scan(manipulator, weld, spec, per_segment=80):
    """Margins at points along every segment of the scan of ``spec`` on ``weld``."""
    path = build_scan(weld, spec)
    points, normals = [], []
    for seg in path.segments:
        u0, u1 = seg.curve.interval
        p = seg.curve.point(np.linspace(u0, u1, per_segment))
        points.append(p)
        normals.append(seg.surface.inward_normal(p))
    p = np.concatenate(points)
    n = np.concatenate(normals)
    phi = orientation_from_normal(manipulator, p, n)
    x = np.column_stack([p, phi])
    q = manipulator.inverse_path(x)  # continuous angles, the real arm's branch
    d3, rho = joint_margins(manipulator.design, q)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    return {
        "s": s,
        "d3": d3,
        "rho": rho,
        "type1": distance_to_type1(manipulator.design, x),
        "type2": distance_to_type2(manipulator.design, x),
        "phi": phi,
    }


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(tempfile.mkdtemp(prefix="pipescan-example-02-"))
    out.mkdir(parents=True, exist_ok=True)
    default = Manipulator.default()
    limits = default.limits
    meander = ScanSpec(pattern=Pattern.MEANDER, offset=0.01, sweep_length=0.05, spacing=0.03)
    cases = [
        (
            "default design, branch weld (run side)",
            default,
            BranchWeld(),
            ScanSpec(**{**vars(meander), "side": Side.RUN, "span": 1.0}),
        ),
        (
            "default design, girth weld 8 cm below the clamp",
            default,
            CircumferentialWeld(radius=0.30, z_weld=-0.08),
            ScanSpec(**{**vars(meander), "side": Side.ABOVE, "span": 0.6}),
        ),
        (
            "transducer 0.297 m out of the arm plane (zk)",
            Manipulator(Design(a1=0.45, a4=0.10, xk=0.05, yk=0.0, zk=0.297, phik=0.0), limits),
            CircumferentialWeld(radius=0.30, z_weld=-0.40),
            ScanSpec(**{**vars(meander), "side": Side.BELOW, "span": 0.6}),
        ),
    ]
    columns = ("min|d3|", "min|rho|", "to type1", "to type2")
    header = f"{'case':50s} " + " ".join(f"{c:>8s}" for c in columns) + "  verdict"
    print(header)
    print("-" * len(header))
    results = []
    for name, manipulator, weld, spec in cases:
        m = margins_along_scan(manipulator, weld, spec)
        results.append((name, manipulator, m))
        problems = []
        if m["d3"].min() < MIN_D3:
            problems.append(f"type 2: |d3| {m['d3'].min() * 1e3:.0f} mm < {MIN_D3 * 1e3:.0f} mm")
        if m["rho"].min() < MIN_RHO:
            problems.append(f"type 1: |rho| {m['rho'].min() * 1e3:.0f} mm < {MIN_RHO * 1e3:.0f} mm")
        verdict = "ok" if not problems else "; ".join(problems)
        print(
            f"{name:50s} {m['d3'].min():8.3f} {m['rho'].min():8.3f} "
            f"{m['type1'].min():8.3f} {m['type2'].min():8.3f}  {verdict}"
        )
    print(f"(metres; thresholds: min_d3 = {MIN_D3:.2f} m, min_rho = {MIN_RHO:.2f} m)")
    print()
    for name, manipulator, m in results:
        radius, height = type2_circle_geometry(manipulator.design, m["phi"])
        print(f"{name}:")
        print(f"  type-1 cylinder radius |zk| = {abs(manipulator.design.zk):.3f} m")
        print(
            f"  type-2 circles for phi in [{m['phi'].min():.2f}, {m['phi'].max():.2f}] rad: "
            f"radius {_m(radius.min())}..{_m(radius.max())} m "
            f"at Z = {_m(height.min())}..{_m(height.max())} m"
        )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=False)
    for name, _, m in results:
        axes[0].plot(m["s"], m["d3"], lw=1.2, label=name)
        axes[1].plot(m["s"], m["rho"], lw=1.2, label=name)
    axes[0].axhline(MIN_D3, color="#d62728", ls="--", lw=1.0, label="min_d3 threshold")
    axes[1].axhline(MIN_RHO, color="#d62728", ls="--", lw=1.0, label="min_rho threshold")
    axes[0].set_ylabel("type-2 margin $|d_3|$ [m]")
    axes[1].set_ylabel(r"type-1 margin $|\rho|$ [m]")
    for ax in axes:
        ax.set_xlabel("distance along the scan path [m]")
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Singularity margins along weld scans for three design / weld cases")
    fig.tight_layout()
    figure = save_figure(fig, out / "design_check.png")  # atomic write, closes the figure
    print(f"\nwrote {figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
