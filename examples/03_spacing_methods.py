"""Example 3: compare the three arc-length methods for spacing sweeps along the branch weld.

The branch weld's centreline (paper eq. 19) is not parametrized by arc length, and its arc
length has no closed form. Sweeps must nevertheless be ``d`` apart along it. This places the
feet with each method and measures the true gaps by quadrature:

- ``equidistant``: equal parameter steps ``d / nominal_speed`` (no arc length at all);
- ``taylor``: the paper's eq. 25 with resolution ``N``, stepping foot to foot;
- ``exact``: the inverse of the arc-length function, to rounding.

It prints the worst gap error of each and draws the error of every gap.

Run::

    python examples/03_spacing_methods.py [OUT_DIR]
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from pipescan.geometry.arclength import ArcLengthMethod, spacing_parameters
from pipescan.geometry.welds import BranchWeld
from pipescan.plotting.plan import save_figure

D = 0.030  # m, sweep spacing d
N = 0.006  # m, resolution of the taylor method


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else Path(tempfile.mkdtemp(prefix="pipescan-example-03-"))
    out.mkdir(parents=True, exist_ok=True)
    weld = BranchWeld(r1=0.30, r2=0.35, z0k=-0.80, gamma=0.0)
    curve = weld.centreline

    results = {}
    print(f"branch weld r1 = {weld.r1} m, r2 = {weld.r2} m")
    print(f"d = {D * 1e3:.0f} mm, N = {N * 1e3:.0f} mm")
    head = ("max |gap - d| [mm]", "relative [%]", "time [ms]")
    print(f"{'method':12s} {'feet':>5s} {head[0]:>19s} {head[1]:>13s} {head[2]:>10s}")
    for method in (ArcLengthMethod.EQUIDISTANT, ArcLengthMethod.TAYLOR, ArcLengthMethod.EXACT):
        t0 = time.perf_counter()
        spacing = spacing_parameters(
            curve,
            D,
            u_start=0.0,
            method=method,
            resolution=N if method is ArcLengthMethod.TAYLOR else None,
        )
        ms = (time.perf_counter() - t0) * 1e3
        results[method] = spacing
        print(
            f"{method.value:12s} {len(spacing.params):5d} {spacing.e_abs * 1e3:19.6g} "
            f"{spacing.e_rel_pct:13.4g} {ms:10.1f}"
        )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ax_log) = plt.subplots(2, 1, figsize=(11, 7.5))
    for method, spacing in results.items():
        err = (np.asarray(spacing.gaps) - spacing.d) * 1e3
        k = np.arange(1, err.size + 1)
        ax.plot(k, err, "o-", ms=3, lw=1.0, label=method.value)
        ax_log.semilogy(k, np.maximum(np.abs(err), 1e-16), "o-", ms=3, lw=1.0, label=method.value)
    ax.axhline(0.0, color="k", lw=0.7)
    ax.set_ylabel("gap error (true gap - d) [mm]")
    ax_log.set_ylabel("|gap error| [mm] (log scale)")
    for a in (ax, ax_log):
        a.set_xlabel("gap number k along the weld (from u = 0)")
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=9)
    fig.suptitle(
        f"Sweep spacing along the branch weld: d = {D * 1e3:.0f} mm, taylor N = {N * 1e3:.0f} mm"
    )
    fig.tight_layout()
    figure = save_figure(fig, out / "spacing_methods.png")
    print(f"wrote {figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
