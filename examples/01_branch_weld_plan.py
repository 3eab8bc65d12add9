"""Example 1: plan a meandering scan of the paper's branch weld, with its files and pictures.

Builds a plan configuration in Python (the same keys as a TOML config), plans the scan, writes
``trajectory.csv``, ``report.json``, the pictures and the URDF of the manipulator (with the
collision geometry of its bodies), and prints a summary. A quarter of the weld is scanned so
that the example runs in a few seconds; pass ``--full`` for the whole weld.

Run::

    python examples/01_branch_weld_plan.py [OUT_DIR] [--full]

OUT_DIR defaults to a new temporary directory.
"""

from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path

from pipescan.io.config import config_from_dict
from pipescan.io.export import write_report_json, write_trajectory_csv
from pipescan.io.urdf import write_urdf
from pipescan.planning.planner import plan_scan
from pipescan.planning.samples import SIDE_CODES
from pipescan.plotting.plan import write_plan_figures


def main(argv: list[str]) -> int:
    full = "--full" in argv
    args = [a for a in argv if a != "--full"]
    out = Path(args[0]) if args else Path(tempfile.mkdtemp(prefix="pipescan-example-01-"))
    out.mkdir(parents=True, exist_ok=True)

    config = config_from_dict(
        {
            # the paper's case: branch pipe r1 = 0.30 m on a run pipe r2 = 0.35 m
            "weld": {"type": "branch", "r1": 0.30, "r2": 0.35, "z0k": -0.80, "gamma": 0.0},
            # a 20 mm wall, a 12.7 mm 60-degree shear-wave probe (the defaults, written out)
            "part": {"wall_thickness": 0.020, "cap_width": 0.026, "haz_width": 0.006},
            "probe": {"footprint": 0.0127, "angles_deg": [60.0]},
            "scan": {
                "pattern": "meander",
                "sides": ["run", "branch"],  # both sides of the weld, a pass each
                "offset": "auto",  # c [m]: the wedge clears the weld cap
                "sweep_length": "auto",  # L [m]: the shortest sweep whose beam covers the weld
                "spacing": "auto",  # d [m]: adjacent tracks overlap by scan.overlap
                "span": 2 * math.pi if full else math.pi / 2,
                "arc_length_method": "exact",
            },
            "motion": {"speed": 0.03, "sample_time": 0.01 if full else 0.02},
        },
        source="examples/01_branch_weld_plan.py",
    )
    plan = plan_scan(config)
    report = plan.report

    written = [
        write_trajectory_csv(plan.trajectory, out / "trajectory.csv"),
        write_report_json(report, out / "report.json"),
        *write_plan_figures(plan, out),
    ]
    # the URDF with the arm's bodies as collision geometry, the holder at the first side's mount
    write_urdf(plan.manipulator, out / "robot.urdf", bodies=plan.arm,
               side=SIDE_CODES.index(plan.path.side))  # fmt: skip
    written.append(out / "robot.urdf")

    spacing = plan.path.spacing
    print(f"branch weld, meander on the {config.side.value} side, span {config.scan.span:.3f} rad")
    print(f"  sweeps            {len(plan.path.feet)} (d = {spacing.d * 1e3:.1f} mm)")
    print(f"  duration          {report.duration_s:.1f} s, {report.samples} samples")
    print(f"  path length       {report.path_length_m:.3f} m")
    print(f"  min |d3|, |rho|   {report.min_d3_m:.3f} m, {report.min_rho_m:.3f} m")
    print(f"  max probe tilt    {report.max_tilt_deg:.1f} deg")
    print(f"  spacing error     {spacing.e_abs * 1e3:.2e} mm ({spacing.e_rel_pct:.2e} %)")
    print(f"  checks            {'all passed' if report.ok else 'VIOLATED'}")
    for v in report.violations:
        print(f"    - {v.message}")
    print(f"files in {out}:")
    for p in written:
        print(f"  {Path(p).name}")
    return 0 if report.ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
