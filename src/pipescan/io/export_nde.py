"""``pipescan export nde``: the scan plan in the NDE open format, and its trigger table.

Into one output directory (replaced whole):

* ``setup.json``: a Setup (format 4.3.0, scenario ``General Weld``) with the specimen -- the
  ``pipeGeometry`` of each scanned pipe (outer radius, wall thickness, outside surface) and the
  ``weldGeometry`` of the ``[part]`` table --, one ``dataMappings`` discrete grid per side of
  the plan (a raster over V and U for a meandering scan, one line over U for a simple one, with
  the plan's resolutions and offsets), the two motion devices (U and V) and one inspection
  group;
* ``triggers.csv``: one row per acquisition position along each sweep, every scan step of the
  distance travelled along the sweep (the first at its first sample, the last at its last
  sample, so the last step may be shorter): ``sweep, side, t, u, v, q1..q4, sample``, with
  ``u, v`` the NDE surface coordinates (:mod:`pipescan.io.nde_coordinates`) and ``sample`` the
  index of the plan sample the trigger follows;
* ``scan-plan.nde``: an HDF5 file with ``/Properties`` and ``/Public/Setup`` (JSON strings)
  and no data yet, which an acquisition can fill.

The Setup leaves out probes and wedges: the format requires a probe's centre frequency and its
wiring to an acquisition unit, which a plan does not know.
"""

from __future__ import annotations

import datetime
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from pipescan.geometry.surfaces import CylinderSurface, Surface, TorusSurface
from pipescan.geometry.welds import Side
from pipescan.io.atomic import atomic_temp, atomic_write_text, staged_directory
from pipescan.io.knots import hermite
from pipescan.io.nde_coordinates import nde_coordinates, side_sign
from pipescan.io.plan_dir import PlanDirectory
from pipescan.planning.samples import SIDE_CODES
from pipescan.planning.scan_spec import Pattern
from pipescan.planning.segments import SegmentKind
from pipescan.version import __version__

__all__ = ["NDE_VERSION", "TRIGGER_COLUMNS", "DEFAULT_SCAN_STEP", "ENCODER_STEPS_PER_M",
           "Triggers", "NdeExport", "plan_triggers", "setup_document", "write_nde"]  # fmt: skip

#: The format version written.
NDE_VERSION = "4.3.0"
#: The columns of ``triggers.csv``, in order.
TRIGGER_COLUMNS = ("sweep", "side", "t", "u", "v", "q1", "q2", "q3", "q4", "sample")
#: Scan step when neither the report nor the caller gives one [m].
DEFAULT_SCAN_STEP = 0.001
#: Resolution of the U and V motion devices (the manipulator's positions, 10 um a step).
ENCODER_STEPS_PER_M = 1e5

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Triggers:
    """The acquisition positions of a plan, one per row (all arrays of shape ``(m,)``).

    ``q`` is ``(m, 4)``; ``side`` the side codes; ``sample`` the index of the sample each
    trigger follows.
    """

    sweep: NDArray[np.int64]
    side: NDArray[np.int64]
    t: FloatArray
    u: FloatArray
    v: FloatArray
    q: FloatArray
    sample: NDArray[np.int64]

    def __len__(self) -> int:
        return int(self.t.size)


def _runs(mask: NDArray[np.bool_], segment: NDArray[np.int64]) -> list[tuple[int, int]]:
    """``[a, b)`` sample ranges of the segments selected by ``mask``, in order."""
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        return []
    cut = np.flatnonzero((np.diff(idx) > 1) | (np.diff(segment[idx]) != 0)) + 1
    return [(int(g[0]), int(g[-1]) + 1) for g in np.split(idx, cut)]


def _targets(s: FloatArray, step: float) -> FloatArray:
    """Trigger distances along a sweep whose samples travelled ``s`` (non-decreasing)."""
    first, last = float(s[0]), float(s[-1])
    grid = step * np.arange(math.ceil(first / step - 1e-9), math.floor(last / step + 1e-9) + 1)
    pts = np.concatenate([[first], grid[grid > first + 1e-12], [last]])
    return np.unique(pts[pts <= last])


def plan_triggers(plan: PlanDirectory, step: float) -> Triggers:
    """The acquisition positions along every sweep of a plan (the path of a simple scan).

    Parameters
    ----------
    plan : PlanDirectory
    step : float
        Distance between triggers along a sweep [m], ``> 0``.
    """
    cfg = plan.config
    kind = SegmentKind.PATH if cfg.scan.pattern is Pattern.SIMPLE else SegmentKind.SWEEP
    t, s, seg = plan.t, np.asarray(plan.columns["s"], float), plan.codes("segment")
    x, dx, q, dq = plan.vector("x"), plan.vector("dx"), plan.q, plan.dq
    side_codes = plan.codes("side")
    rows: dict[str, list[NDArray[np.generic]]] = {k: [] for k in TRIGGER_COLUMNS}
    signs: dict[int, float] = {}
    given = cfg.scan.start_angle
    start = float(cfg.weld.default_start if given is None else given)
    span = float(cfg.weld.max_span(start) if cfg.scan.span is None else cfg.scan.span)
    for number, (a, b) in enumerate(_runs(plan.is_kind(kind), seg)):
        ss = np.maximum.accumulate(s[a:b])
        target = _targets(ss, step)
        i = np.clip(np.searchsorted(ss, target, side="right") - 1, 0, max(b - a - 2, 0))
        j = np.minimum(i + 1, b - a - 1)
        gap = ss[j] - ss[i]
        f = np.where(gap > 0, (target - ss[i]) / np.where(gap > 0, gap, 1.0), 0.0)
        i0, i1 = a + i, a + j
        tt = t[i0] + f * (t[i1] - t[i0])
        same = i1 == i0
        t1 = np.where(same, t[i0] + 1.0, t[i1])
        qq = hermite(t[i0], t1, (q[i0], dq[i0]), (q[i1], dq[i1]), tt)
        pp = hermite(t[i0], t1, (x[i0, :3], dx[i0, :3]), (x[i1, :3], dx[i1, :3]), tt)
        code = int(side_codes[a])
        side = SIDE_CODES[code]
        if code not in signs:
            signs[code] = side_sign(
                cfg.weld, side, x[np.flatnonzero((side_codes == code) & plan.is_kind(kind)), :3]
            )
        u, v = nde_coordinates(cfg.weld, side, pp, start, span, signs[code])
        rows["sweep"].append(np.full(tt.size, number, dtype=np.int64))
        rows["side"].append(np.full(tt.size, code, dtype=np.int64))
        rows["t"].append(tt)
        rows["u"].append(u)
        rows["v"].append(v)
        rows["q1"].append(qq)
        rows["sample"].append(i0.astype(np.int64))
    cat = {k: np.concatenate(v) if v else np.zeros(0) for k, v in rows.items() if k != "q1"}
    qs = np.concatenate(rows["q1"]) if rows["q1"] else np.zeros((0, 4))
    real = {k: np.asarray(cat[k], dtype=np.float64) for k in ("t", "u", "v")}
    return Triggers(cat["sweep"].astype(np.int64), cat["side"].astype(np.int64), real["t"],
                    real["u"], real["v"], np.asarray(qs, dtype=np.float64),
                    cat["sample"].astype(np.int64))  # fmt: skip


def _triggers_text(tr: Triggers) -> str:
    lines = [",".join(TRIGGER_COLUMNS)]
    for k in range(len(tr)):
        nums = (tr.t[k], tr.u[k], tr.v[k], *tr.q[k])
        lines.append(f"{tr.sweep[k]},{SIDE_CODES[tr.side[k]].value},"
                     + ",".join(repr(float(x)) for x in nums) + f",{tr.sample[k]}")  # fmt: skip
    return "\n".join(lines) + "\n"


def _outer_radius(surface: Surface) -> float | None:
    """The outer radius of a pipe surface (a bend's tube radius), None where unknown."""
    if isinstance(surface, CylinderSurface):
        return float(surface.radius)
    if isinstance(surface, TorusSurface):
        return float(surface.torus.tube_radius)
    return None


def _specimen(plan: PlanDirectory, side: Side, number: int) -> dict[str, object]:
    cfg = plan.config
    part = cfg.part
    thickness = part.branch_wall_thickness if side is Side.BRANCH else part.wall_thickness
    pipe: dict[str, object] = {"thickness": float(thickness),
                               "surfaces": [{"id": 0, "name": "Outside"}]}  # fmt: skip
    radius = _outer_radius(cfg.weld.surface(side))
    if radius is not None:
        pipe["outerRadius"] = radius
    weld = {
        "weldAngle": 90.0 if cfg.weld.closed else 0.0,  # a girth weld, or an axial seam
        "bevelShape": "V",
        "symmetry": "Symmetric",
        "heatAffectedZoneWidth": float(part.haz_width),
        "upperCap": {"width": float(part.cap_width), "height": float(part.cap_height)},
    }
    return {"id": number, "pipeGeometry": pipe, "weldGeometry": weld}


def _axis(name: str, values: FloatArray, resolution: float, device: int) -> dict[str, object]:
    lo = float(np.min(values)) if values.size else 0.0
    hi = float(np.max(values)) if values.size else 0.0
    quantity = max(1, int(math.floor((hi - lo) / resolution + 1e-6)) + 1)
    return {"axis": f"{name}Coordinate", "name": name, "quantity": quantity,
            "resolution": float(resolution), "offset": lo, "motionDeviceId": device,
            "unit": "Meter"}  # fmt: skip


def setup_document(plan: PlanDirectory, triggers: Triggers, step: float) -> dict[str, object]:
    """The NDE Setup of a plan (a JSON-ready dict) over its trigger positions."""
    cfg = plan.config
    simple = cfg.scan.pattern is Pattern.SIMPLE
    sides = [SIDE_CODES.index(side) for side in (cfg.scan.sides or (cfg.side,))]
    specimens, mappings = [], []
    for number, code in enumerate(sides):
        side = SIDE_CODES[code]
        specimens.append(_specimen(plan, side, number))
        mine = triggers.side == code
        u, v = triggers.u[mine], triggers.v[mine]
        if simple:
            u_axis = _axis("U", u, step, 0)
        else:  # one column per sweep: the feet, ``spacing`` apart from the first
            feet = np.unique(triggers.sweep[mine])
            u_axis = _axis("U", np.zeros(1), float(cfg.scan.spacing), 0)
            u_axis["quantity"] = int(feet.size)
        dims = [u_axis] if simple else [_axis("V", v, step, 1), u_axis]
        mappings.append({"id": number, "specimenId": number, "surfaceId": 0, "discreteGrid": {
            "scanPattern": "OneLineScan" if simple else "RasterScan",
            "uCoordinateOrientation": "Around" if cfg.weld.closed else "Along",
            "dimensions": dims,
        }})  # fmt: skip
    encoder = {"mode": "Quadrature", "stepResolution": ENCODER_STEPS_PER_M,
               "unit": "StepPerMeter", "preset": 0.0}  # fmt: skip
    return {
        "$schema": f"./Setup-Schema-{NDE_VERSION}.json",
        "version": NDE_VERSION,
        "scenario": "General Weld",
        "groups": [{"id": 0, "name": "scan plan", "usage": "pipescan scan plan, no data yet"}],
        "specimens": specimens,
        "dataMappings": mappings,
        "motionDevices": [{"id": 0, "name": "U (along the weld)", "encoder": dict(encoder)},
                          {"id": 1, "name": "V (across the weld)", "encoder": dict(encoder)}],
    }  # fmt: skip


def properties_document() -> dict[str, object]:
    """The ``/Properties`` JSON of an ``.nde`` file written now by pipescan."""
    now = datetime.datetime.now(datetime.UTC).replace(microsecond=0)
    return {
        "$schema": f"./Properties-Schema-{NDE_VERSION}.json",
        "file": {
            "creationDate": now.isoformat().replace("+00:00", "Z"),
            "formatVersion": NDE_VERSION,
            "createdByAppName": "pipescan",
            "createdByAppVersion": __version__,
        },  # fmt: skip
        "methods": ["UT"],
    }


def _write_nde_file(path: Path, setup: dict[str, object]) -> None:
    import h5py

    with atomic_temp(path) as (fd, name):
        os.close(fd)
        with h5py.File(name, "w") as f:
            text = h5py.string_dtype("utf-8")
            f.create_dataset("Properties", data=json.dumps(properties_document()), dtype=text)
            f.create_group("Public").create_dataset("Setup", data=json.dumps(setup), dtype=text)


@dataclass(frozen=True)
class NdeExport:
    """What :func:`write_nde` wrote: the directory, the triggers and the scan step [m]."""

    path: Path
    triggers: Triggers
    step: float
    setup: dict[str, object]


def write_nde(
    plan: PlanDirectory, out: str | os.PathLike[str], *, step: float | None = None
) -> NdeExport:
    """Write ``setup.json``, ``triggers.csv`` and ``scan-plan.nde`` into ``out`` (replaced whole).

    Parameters
    ----------
    plan : PlanDirectory
    out : path-like
    step : float, optional
        Scan step between triggers along a sweep [m]; default the report's
        ``acquisition.scan_step``, else :data:`DEFAULT_SCAN_STEP`.
    """
    from pipescan.errors import InputError

    step = step if step is not None else plan.scan_step or DEFAULT_SCAN_STEP
    if not (math.isfinite(step) and step > 0):
        raise InputError(f"--scan-step must be > 0 m, got {step!r}")
    triggers = plan_triggers(plan, step)
    setup = setup_document(plan, triggers, step)
    target = Path(out)
    with staged_directory(target) as stage:
        atomic_write_text(stage / "setup.json", json.dumps(setup, indent=2) + "\n")
        atomic_write_text(stage / "triggers.csv", _triggers_text(triggers))
        _write_nde_file(stage / "scan-plan.nde", setup)
    return NdeExport(target, triggers, step, setup)
