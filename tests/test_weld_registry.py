"""The weld registry, and a fifth weld type defined, registered and planned from this module.

The fifth type is a mitre weld on the clamped pipe: the joint of the pipe (radius ``R``, axis
``z0``) with a second pipe cut at an angle, so the weld is the ellipse where a tilted plane
meets the cylinder, ``Phi(w) = (R cos w, R sin w, z_weld + R tan(tilt) cos w)``. It scans from
the straight pipe (side ``above``) with sweeps up ``z0`` from the weld. Its references are
exact: every scan point lies on the cylinder ``X^2 + Y^2 = R^2``, and the true gaps between the
feet are measured here by adaptive quadrature (``scipy.integrate.quad``) of ``|Phi'(w)|``,
written out by hand below.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import quad

from pipescan.errors import InputError, ParameterError
from pipescan.geometry.curves import Curve, Line, ShiftedCurve
from pipescan.geometry.surfaces import CylinderSurface
from pipescan.geometry.welds import (
    WELD_TYPES,
    BranchWeld,
    CircumferentialWeld,
    ElbowWeld,
    LongitudinalWeld,
    Side,
    Sweep,
    Weld,
    register_weld,
)
from pipescan.geometry.welds.base import AffineOffset, Mesh, check_offsets, oriented
from pipescan.kinematics import Manipulator
from pipescan.planning.checks_spec import ChecksSpec
from pipescan.planning.coverage.part import ProbeSpec
from pipescan.planning.motion_spec import MotionSpec
from pipescan.planning.plan_config import PlanConfig
from pipescan.planning.planner import plan_scan
from pipescan.planning.samples import KIND_CODES
from pipescan.planning.scan_spec import ScanSpec
from pipescan.planning.segments import SegmentKind
from pipescan.validation import set_number

Z0 = np.array([0.0, 0.0, 1.0])


def test_the_registry_holds_the_four_weld_types_in_order():
    assert list(WELD_TYPES) == ["circumferential", "longitudinal", "elbow", "branch"]
    assert WELD_TYPES["branch"] is BranchWeld and WELD_TYPES["elbow"] is ElbowWeld
    assert WELD_TYPES["circumferential"] is CircumferentialWeld
    assert WELD_TYPES["longitudinal"] is LongitudinalWeld
    for word, cls in WELD_TYPES.items():
        assert cls.weld_type == word and issubclass(cls, Weld)
        # The parameters are the dataclass fields, each with a default.
        assert all(f.default is not dataclasses.MISSING for f in dataclasses.fields(cls))
    assert [f.name for f in dataclasses.fields(BranchWeld)] == ["r1", "r2", "z0k", "gamma"]


def test_register_weld_refuses_what_is_not_a_weld_type():
    with pytest.raises(InputError, match="dataclass subclass of Weld"):
        register_weld(int)  # type: ignore[type-var]

    @dataclass(frozen=True)
    class Copy(CircumferentialWeld):
        weld_type: ClassVar[str] = "circumferential"

    with pytest.raises(InputError, match="already registered by CircumferentialWeld"):
        register_weld(Copy)
    assert WELD_TYPES["circumferential"] is CircumferentialWeld


# --------------------------------------------------------------------------------------------
# the fifth weld type


@dataclass(frozen=True)
class MitreCurve(Curve):
    """``(R cos w, R sin w, z_weld + R tan(tilt) cos w)`` on ``[0, 2 pi]``, periodic."""

    radius: float
    z_weld: float
    tilt: float

    @property
    def interval(self) -> tuple[float, float]:
        return (0.0, 2.0 * math.pi)

    @property
    def period(self) -> float | None:
        return 2.0 * math.pi

    @property
    def nominal_speed(self) -> float:
        return self.radius

    def point(self, u: ArrayLike) -> NDArray[np.float64]:
        w = np.asarray(u, dtype=float)
        r, k = self.radius, math.tan(self.tilt)
        return np.stack([r * np.cos(w), r * np.sin(w), self.z_weld + r * k * np.cos(w)], -1)

    def d1(self, u: ArrayLike) -> NDArray[np.float64]:
        w = np.asarray(u, dtype=float)
        r, k = self.radius, math.tan(self.tilt)
        return np.stack([-r * np.sin(w), r * np.cos(w), -r * k * np.sin(w)], -1)

    def d2(self, u: ArrayLike) -> NDArray[np.float64]:
        w = np.asarray(u, dtype=float)
        r, k = self.radius, math.tan(self.tilt)
        return np.stack([-r * np.cos(w), -r * np.sin(w), -r * k * np.cos(w)], -1)


@dataclass(frozen=True)
class MitreWeld(Weld):
    """A mitre weld on the clamped pipe, scanned from the straight pipe above it.

    Parameters
    ----------
    radius : float [m]
        Outer radius of the pipe, ``> 0``.
    z_weld : float [m]
        Height of the weld's centre on the pipe axis.
    tilt : float [rad]
        Angle of the cut plane to the horizontal, ``0 <= tilt < pi / 4``.
    """

    radius: float = 0.30
    z_weld: float = -0.40
    tilt: float = 0.15

    weld_type: ClassVar[str] = "mitre"
    sides: ClassVar[tuple[Side, ...]] = (Side.ABOVE,)

    def __post_init__(self) -> None:
        set_number(self, "radius", gt=0.0, unit="m")
        set_number(self, "z_weld", unit="m")
        set_number(self, "tilt", ge=0.0, lt=math.pi / 4, unit="rad")

    @property
    def centreline(self) -> MitreCurve:
        return MitreCurve(self.radius, self.z_weld, self.tilt)

    def surface(self, side: Side) -> CylinderSurface:
        self.check_side(side)
        return CylinderSurface(self.radius)

    def sweep(self, side: Side, foot: float, v0: float, v1: float, **_: object) -> Sweep:
        self.check_side(side)
        v0, v1 = check_offsets(v0, v1, "MitreWeld.sweep")
        lo, hi = min(v0, v1), max(v0, v1)
        base = self.centreline.point(float(foot))
        line = Line(base + lo * Z0, base + hi * Z0)
        return oriented(line, AffineOffset(lo, 1.0, 0.0), float(foot), v0, v1)

    def offset_curve(self, side: Side, v: float, w0: float, w1: float, **_: object) -> Curve:
        self.check_side(side)
        return ShiftedCurve(self.centreline, float(v) * Z0, w0, w1)

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        return CylinderSurface(self.radius).distance(points)

    def meshes(self, side: Side | None = None, extent: float = 0.15) -> list[Mesh]:
        a, f = np.meshgrid(np.linspace(0, 2 * np.pi, 73), np.linspace(0, 1, 9), indexing="ij")
        z = self.centreline.point(a)[..., 2] + f * extent
        return [("pipe", self.radius * np.cos(a), self.radius * np.sin(a), z)]


@pytest.fixture
def mitre() -> Iterator[type[MitreWeld]]:
    cls = register_weld(MitreWeld)
    yield cls
    del WELD_TYPES["mitre"]


def _true_length(weld: MitreWeld, w0: float, w1: float) -> float:
    """Arc length of the mitre ellipse by quadrature of the hand-written ``|Phi'(w)|``."""
    r, k = weld.radius, math.tan(weld.tilt)

    def speed(w: float) -> float:
        return r * math.sqrt(1.0 + (k * math.sin(w)) ** 2)

    return float(quad(speed, w0, w1, epsabs=0.0, epsrel=1e-13, limit=200)[0])


def test_a_registered_weld_type_is_in_the_registry_and_validates(mitre):
    assert WELD_TYPES["mitre"] is MitreWeld
    assert [f.name for f in dataclasses.fields(MitreWeld)] == ["radius", "z_weld", "tilt"]
    with pytest.raises(ParameterError, match=r"MitreWeld\.tilt = 1\.0: must be >= 0") as info:
        MitreWeld(tilt=1.0)
    assert (info.value.owner, info.value.parameter) == ("MitreWeld", "tilt")
    with pytest.raises(ParameterError, match=r"ScanSpec\.side = 'below'.*valid sides: 'above'"):
        MitreWeld().check_side("below")


def test_a_registered_weld_type_plans_end_to_end(mitre):
    weld = WELD_TYPES["mitre"]()
    spacing, span = 0.05, 1.5
    scan = ScanSpec(side=Side.ABOVE, offset=0.01, sweep_length=0.03, spacing=spacing, span=span)
    config = PlanConfig(
        manipulator=Manipulator.default(),
        weld=weld,
        side=Side.ABOVE,
        scan=scan,
        motion=MotionSpec(),
        checks=ChecksSpec(min_volume_coverage=0.0),  # the motion is tested here, not coverage
        probe=ProbeSpec(footprint=0.06),
    )
    plan = plan_scan(config)
    assert plan.report.ok, plan.report.violations

    # The feet are `spacing` apart along the weld (true arc length, by quadrature).
    feet = np.asarray(plan.path.feet)
    expected = math.floor(_true_length(weld, 0.0, span) / spacing) + 1
    assert feet.size == expected
    gaps = [_true_length(weld, a, b) for a, b in zip(feet[:-1], feet[1:], strict=True)]
    np.testing.assert_allclose(gaps, spacing, rtol=0, atol=1e-10)

    # Every scan sample lies on the pipe, and sweeps run from c to c + L along z0.
    scan_kinds = [KIND_CODES.index(SegmentKind.SWEEP), KIND_CODES.index(SegmentKind.INDEX)]
    n_scan = 0
    for block in plan.trajectory.blocks(4096):
        on_scan = np.isin(block.kind, scan_kinds)
        x = block.x[on_scan, :3]
        n_scan += x.shape[0]
        radial = np.hypot(x[:, 0], x[:, 1])
        np.testing.assert_allclose(radial, weld.radius, rtol=0, atol=1e-9)
        sweep = block.kind == KIND_CODES.index(SegmentKind.SWEEP)
        xs = block.x[sweep, :3]
        w = np.arctan2(xs[:, 1], xs[:, 0])
        height = xs[:, 2] - (weld.z_weld + weld.radius * math.tan(weld.tilt) * np.cos(w))
        assert np.all(height >= 0.01 - 1e-9) and np.all(height <= 0.04 + 1e-9)
        np.testing.assert_allclose(height, block.v[sweep], rtol=0, atol=1e-9)
    assert n_scan > 100


def test_a_weld_type_of_another_package_reaches_the_command_through_an_entry_point(
    tmp_path, monkeypatch, capsys
):
    """An installed package names its weld module under the entry-point group
    ``pipescan.welds``; the config layer and ``pipescan example-config`` then know the type,
    with the example config that stands beside the module."""
    from importlib import metadata

    from pipescan.cli import main
    from pipescan.geometry.welds import registry
    from pipescan.io.config import config_from_text, example_config, weld_type_names

    pkg = tmp_path / "site"
    pkg.mkdir()
    (pkg / "ring_plugin.py").write_text(
        "from dataclasses import dataclass\n"
        "from typing import ClassVar\n"
        "from pipescan.geometry.welds import CircumferentialWeld, register_weld\n\n"
        "@register_weld\n"
        "@dataclass(frozen=True)\n"
        "class PluginRingWeld(CircumferentialWeld):\n"
        "    weld_type: ClassVar[str] = 'plugin-ring'\n"
    )
    example = '[weld]\ntype = "plugin-ring"\nradius = 0.25\n[scan]\npattern = "meander"\n'
    (pkg / "plugin-ring.toml").write_text(example)
    monkeypatch.syspath_prepend(str(pkg))
    entry = metadata.EntryPoint("ring", "ring_plugin", registry.PLUGIN_GROUP)
    seen = []

    def entry_points(*, group):
        seen.append(group)
        return [entry] if group == registry.PLUGIN_GROUP else []

    monkeypatch.setattr(registry.metadata, "entry_points", entry_points)
    monkeypatch.setattr(registry, "_plugins_loaded", False)
    monkeypatch.delitem(sys.modules, "ring_plugin", raising=False)
    try:
        assert "plugin-ring" in weld_type_names()
        assert seen == [registry.PLUGIN_GROUP]
        assert registry.load_weld_plugins() == ()  # once per process
        cfg = config_from_text(example)
        assert type(cfg.weld).__name__ == "PluginRingWeld" and cfg.weld.radius == 0.25
        assert example_config("plugin-ring", "simple").startswith('[weld]\ntype = "plugin-ring"')
        assert main(["example-config", "plugin-ring"]) == 0
        assert 'type = "plugin-ring"' in capsys.readouterr().out
    finally:
        registry.WELD_TYPES.pop("plugin-ring", None)


def test_a_broken_weld_plugin_is_named_in_one_line(monkeypatch):
    from importlib import metadata

    from pipescan.errors import InputError
    from pipescan.geometry.welds import registry

    entry = metadata.EntryPoint("broken", "no_such_module_here", registry.PLUGIN_GROUP)
    monkeypatch.setattr(registry.metadata, "entry_points", lambda *, group: [entry])
    monkeypatch.setattr(registry, "_plugins_loaded", False)
    with pytest.raises(InputError, match=r"weld plug-in 'broken' \(no_such_module_here\) failed "
                       r"to load: ModuleNotFoundError"):  # fmt: skip
        registry.load_weld_plugins()
