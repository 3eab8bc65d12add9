"""The curve base class: closedness, length and the arc-length table the curve owns; the bounds
of an open curve with a period; the Newton inversion on short spline curves.

References are independent of the code under test: closed forms (line and circle lengths) and
adaptive Gauss-Kronrod quadrature (``scipy.integrate.quad``) of ``|Phi'(u)|``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import quad

from pipescan.errors import InputError
from pipescan.geometry.arclength import arc_length, curve_length, parameter_at_arc_length
from pipescan.geometry.curves import (
    AxialLine,
    CircleArc,
    Curve,
    CylinderIntersection,
    CylinderSplineCurve,
    Line,
    Reversed,
    RunPipeSection,
    ShiftedCurve,
    Torus,
    TorusCircle,
    TorusOffsetCurve,
)
from pipescan.geometry.surfaces import CylinderSurface, Surface, TorusSurface
from pipescan.geometry.welds import BranchWeld, Side

ARC = CircleArc([0.0, 0.0, 0.0], 0.3, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.0, 1.0)
TORUS = Torus([0.0, 0.0, -0.35], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0], 0.45, 0.3)


def ref_length(curve: Curve, u0: float, u1: float) -> float:
    """Adaptive Gauss-Kronrod (QUADPACK) of ``|Phi'|`` at relative accuracy 1e-13."""

    def speed(x: float) -> float:
        return float(np.linalg.norm(curve.d1(x)))

    val, _ = quad(speed, u0, u1, epsabs=0.0, epsrel=1e-13, limit=400)
    return float(val)


# --------------------------------------------------------------------------------------------
# the bound of an open curve that has a period


def test_arc_length_refuses_parameters_outside_an_open_arc_with_a_period() -> None:
    """A [0, 1] circle arc has a period (2 pi) but is open: u = 3 is not on it."""
    assert ARC.period is not None and not ARC.closed
    with pytest.raises(InputError, match=r"u1=3\.0 lies outside"):
        arc_length(ARC, 0.0, 3.0)
    with pytest.raises(InputError, match=r"u0=-0\.5 lies outside"):
        arc_length(ARC, -0.5, 0.5)
    # parameter_at_arc_length refuses the same start, consistently.
    with pytest.raises(InputError, match=r"u_start=3\.0 lies outside"):
        parameter_at_arc_length(ARC, 3.0, 0.1)
    # Inside, the length is the closed form R (u1 - u0).
    assert float(arc_length(ARC, 0.25, 1.0)) == pytest.approx(0.3 * 0.75, rel=1e-14)


def test_a_closed_curve_still_takes_any_parameters() -> None:
    circle = CircleArc([0.0, 0.0, 0.0], 0.3, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    assert circle.closed
    assert float(arc_length(circle, 0.0, 3.0 * np.pi)) == pytest.approx(0.9 * np.pi, rel=1e-13)


# --------------------------------------------------------------------------------------------
# what the base class derives


CURVES: dict[str, Curve] = {
    "line": Line([0.1, 0.2, -0.3], [0.4, -0.2, 0.9]),
    "axial": AxialLine(0.3, 0.0, -0.6, -0.3),
    "arc": ARC,
    "torus_circle": TorusCircle(TORUS, 2.5, 0.0, np.pi / 2),
    "branch": CylinderIntersection(0.3, 0.35, -0.8, 0.0),
    "run_section": RunPipeSection(0.35, -0.8, 0.0, 0.6, 0.3, 0.4),
    "shifted": ShiftedCurve(CylinderIntersection(0.3, 0.35, -0.8), np.array([0, 0, 0.05]), 0, 1),
    "torus_offset": TorusOffsetCurve(TORUS, 0.05, 0.3, 0.0, 1.0),
    "reversed": Reversed(RunPipeSection(0.35, -0.8, 0.1, 0.6, 0.3, 0.4)),
}


@pytest.mark.parametrize("name", sorted(CURVES))
def test_every_curve_has_the_whole_face_and_its_exact_length(name: str) -> None:
    curve = CURVES[name]
    assert isinstance(curve, Curve)
    a, b = curve.interval
    assert curve.length == pytest.approx(ref_length(curve, a, b), rel=1e-12)
    assert curve_length(curve) == curve.length
    u = np.linspace(a, b, 7).reshape(7, 1)
    for f in (curve.point, curve.d1, curve.d2):
        assert f(u).shape == (7, 1, 3)
    assert curve.speed(u).shape == (7, 1)


def test_closed_forms_of_the_constant_speed_curves() -> None:
    line = CURVES["line"]
    assert line.length == float(np.linalg.norm(np.array([0.3, -0.4, 1.2])))
    assert ARC.length == 0.3 * 1.0
    assert ARC.constant_speed == 0.3 and CURVES["branch"].constant_speed is None
    assert Reversed(ARC).constant_speed == 0.3
    # Closed forms need no table.
    fresh = CircleArc([0.0, 0.0, 0.0], 0.3, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], 0.0, 1.0)
    _ = fresh.length, parameter_at_arc_length(fresh, 0.2, [0.0, 0.1])
    assert "arc_table" not in vars(fresh)


def test_the_table_belongs_to_the_curve_and_is_built_once() -> None:
    """More curves than any fixed-size cache would hold: each keeps its own table."""
    curves = [CylinderIntersection(0.3, 0.35 + 1e-5 * k, -0.8) for k in range(1100)]
    tables = [c.arc_table for c in curves]
    for c in curves:
        parameter_at_arc_length(c, 0.1, [0.0, 0.2])
        curve_length(c)
    assert all(c.arc_table is t for c, t in zip(curves, tables, strict=True))
    # A reversed open curve inverts on the table of the curve it reverses.
    section = RunPipeSection(0.35, -0.8, 0.0, 0.6, 0.3, 0.4)
    rev = Reversed(section)
    u = parameter_at_arc_length(rev, 0.3, [0.05])
    assert "arc_table" in vars(section) and "arc_table" not in vars(rev)
    assert ref_length(rev, 0.3, float(u[0])) == pytest.approx(0.05, abs=1e-12)


def test_a_subclass_writes_only_the_protocol() -> None:
    @dataclass(frozen=True)
    class Helix(Curve):
        """``(r cos u, r sin u, p u)`` on ``[0, 4 pi]``: speed ``sqrt(r^2 + p^2)``."""

        r: float = 0.2
        p: float = 0.05

        @property
        def interval(self) -> tuple[float, float]:
            return (0.0, 4 * np.pi)

        @property
        def nominal_speed(self) -> float:
            return self.r

        def point(self, u: ArrayLike) -> NDArray[np.float64]:
            u = np.asarray(u, dtype=float)
            return np.stack([self.r * np.cos(u), self.r * np.sin(u), self.p * u], axis=-1)

        def d1(self, u: ArrayLike) -> NDArray[np.float64]:
            u = np.asarray(u, dtype=float)
            return np.stack([-self.r * np.sin(u), self.r * np.cos(u), self.p + 0 * u], axis=-1)

        def d2(self, u: ArrayLike) -> NDArray[np.float64]:
            u = np.asarray(u, dtype=float)
            return np.stack([-self.r * np.cos(u), -self.r * np.sin(u), 0 * u], axis=-1)

    helix = Helix()
    assert not helix.closed and helix.period is None and helix.constant_speed is None
    assert helix.length == pytest.approx(4 * np.pi * np.hypot(0.2, 0.05), rel=1e-13)
    u = parameter_at_arc_length(helix, 1.0, [0.5])
    assert float(u[0]) == pytest.approx(1.0 + 0.5 / np.hypot(0.2, 0.05), rel=1e-13)
    with pytest.raises(TypeError, match="abstract"):
        Curve()  # type: ignore[abstract]


def test_surfaces_are_on_one_base_class() -> None:
    for surface in (CylinderSurface(0.3), TorusSurface(TORUS)):
        assert isinstance(surface, Surface)
    with pytest.raises(TypeError, match="abstract"):
        Surface()  # type: ignore[abstract]


# --------------------------------------------------------------------------------------------
# Newton on the run side's spline offset curves


class _Counting(Curve):
    """Delegates to a curve and counts the calls of ``d2`` (one per Newton iteration: the
    table and ``s(u)`` use only ``d1``)."""

    def __init__(self, inner: Curve) -> None:
        self.inner = inner
        self.d2_calls = 0

    @property
    def interval(self) -> tuple[float, float]:
        return self.inner.interval

    @property
    def nominal_speed(self) -> float:
        return self.inner.nominal_speed

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.inner.point(u)

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        return self.inner.d1(u)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        self.d2_calls += 1
        return self.inner.d2(u)


@pytest.mark.parametrize("n_sweeps", [100, 1000, 3000])
def test_inversion_on_short_spline_curves_converges_in_few_iterations(n_sweeps: int) -> None:
    """Index moves between feet 2 pi / n apart on the run pipe: the tolerance of the old
    inversion (1e-14 of the curve's length) fell below the rounding floor of these short curves,
    so every call ran to the cap of 30 iterations."""
    weld = BranchWeld()
    width = 2 * np.pi / n_sweeps
    for w0 in (0.3, 1.2, 2.9):
        inner = weld.offset_curve(Side.RUN, 0.06, w0, w0 + width)
        assert isinstance(inner, CylinderSplineCurve)
        curve = _Counting(inner)
        total = ref_length(inner, w0, w0 + width)
        s = np.linspace(0.0, total, 41)[1:-1]
        curve.arc_table  # noqa: B018 - build the table first: it uses no d2
        calls = curve.d2_calls
        u = parameter_at_arc_length(curve, w0, s)
        assert curve.d2_calls - calls <= 3, (n_sweeps, w0, curve.d2_calls - calls)
        # s(u(s)) = s to 1e-12 of the curve's length (a relative error that small against s
        # itself is below what one ulp of u is worth at the shortest targets).
        got = np.array([ref_length(inner, w0, float(x)) for x in u])
        assert np.max(np.abs(got - s)) <= 1e-12 * total


def test_derivatives_at_once_equal_point_d1_d2_on_every_curve_the_scans_use():
    """``Curve.derivatives`` (one shared evaluation where a curve has one) against the three
    methods called apart, on the sweeps and index curves of every shipped weld, both ways."""
    import numpy as np

    from pipescan.io.config import config_from_text, example_config
    from pipescan.planning.coverage.resolve import resolve_scan
    from pipescan.planning.scan import build_passes

    seen = set()
    for weld in ("branch", "circumferential", "longitudinal", "elbow"):
        cfg = config_from_text(example_config(weld))
        scan = resolve_scan(cfg.weld, cfg.scan, cfg.part, cfg.probe, cfg.checks)
        for path in build_passes(cfg.weld, scan):
            for seg in path.segments[:6]:
                curve = seg.curve
                seen.add(type(curve).__name__)
                a, b = curve.interval
                u = np.linspace(a, b, 7)
                got = curve.derivatives(u)
                for g, ref in zip(got, (curve.point(u), curve.d1(u), curve.d2(u)), strict=True):
                    np.testing.assert_allclose(g, ref, rtol=0, atol=1e-15)
    assert {"Reversed", "UnrolledParallelCurve"} <= seen
