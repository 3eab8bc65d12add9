"""How far each of the arm's bodies is from the part: the measure behind the clearance check.

The bodies (:class:`~pipescan.planning.bodies_spec.BodiesSpec`): three capsules for the links
(:func:`pipescan.kinematics.bodies.link_segments`) and a box for the probe holder and wedge in
the transducer frame, its contact face through the transducer point, ``holder_length`` along
the beam (of the side's mount: from ``index_to_front`` ahead of the index point back), and
``holder_width`` across it. The solids: the weld's pipes and cap (``Weld.solids``) and the
clamp ring, a band ``clamp_ring[0]`` thick and ``clamp_ring[1]`` wide around the clamped pipe at
``Z = 0``. Link 1 is fixed to the ring and starts where it leaves it, so it is not measured
against the ring. While the probe is on the surface, or within the stand-off of it (the
touch-down's reach, where the transducer point is no farther than ``standoff`` from the part),
the box's lowest ``contact_height`` (the wedge, which the gimbal sets flat on the part) is
exempt.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from pipescan.geometry.solids import Cylinder, Intersection, Slab, Solid
from pipescan.geometry.welds import Weld
from pipescan.kinematics.bodies import LINK_NAMES, link_segments, transducer_frame
from pipescan.kinematics.design import Design
from pipescan.planning.bodies_spec import BodiesSpec
from pipescan.planning.coverage.part import PartSpec, ProbeSpec
from pipescan.planning.samples import SIDE_CODES

__all__ = ["BODY_NAMES", "ArmClearance", "body_phrase", "solid_phrase"]

FloatArray = NDArray[np.float64]

#: The bodies measured, in the order of :meth:`ArmClearance.distances`' columns.
BODY_NAMES: tuple[str, ...] = (*LINK_NAMES, "holder")

#: Configurations measured at once.
CHUNK = 8192

#: Distances beyond ``min_clearance`` plus this [m] need not be exact (lower bounds suffice).
NEAR_BAND = 0.05


def body_phrase(name: str) -> str:
    """A body's name as a message says it (``"holder"`` -> ``"the probe holder"``)."""
    return "the probe holder" if name == "holder" else name


def solid_phrase(name: str) -> str:
    """A solid's name as a message says it (``"run"`` -> ``"the run pipe"``)."""
    return {"run": "the run pipe", "branch": "the branch pipe", "cap": "the weld cap"}.get(
        name, f"the {name}"
    )


@dataclass(frozen=True)
class ArmClearance:
    """The arm's bodies and the part's solids; :meth:`distances` measures one from the other.

    Build it with :meth:`build`. Attributes as the module describes; ``mounts_deg[c]`` is the
    probe's mount on the side of code ``c`` (:data:`~pipescan.planning.samples.SIDE_CODES`);
    ``ring_radii`` the clamp ring's inner radius (the clamped pipe's) and outer radius [m] and
    ``ring_width`` its width along ``z0`` [m], centred on ``Z = 0``; the solid ``ring`` is the
    disc of the outer radius over that width (the pipe inside it is a solid anyway).
    """

    design: Design
    solids: tuple[Solid, ...]
    ring: Solid
    ring_radii: tuple[float, float]
    ring_width: float
    link_radius: tuple[float, float, float]
    link1_start: float
    holder: tuple[float, float, float]
    index_to_front: float
    contact_height: float
    mounts_deg: tuple[float, ...]
    far: float = math.inf
    standoff: float = 0.0

    @classmethod
    def build(
        cls,
        design: Design,
        weld: Weld,
        part: PartSpec,
        probe: ProbeSpec,
        bodies: BodiesSpec,
        *,
        mounts_deg: Mapping[str, float] | None = None,
        min_clearance: float = 0.0,
        standoff: float = 0.0,
    ) -> ArmClearance:
        """The bodies of ``design`` against ``weld``'s solids (its cap from ``part``).

        ``mounts_deg`` maps a side's word to the probe's mount there (0 where not given);
        ``standoff`` [m] is how far off the surface the wedge stays exempt.
        """
        radius = weld.clamped_radius
        thickness, width = bodies.clamp_ring
        ring = Intersection("clamp ring", (
            Cylinder("clamp ring", radius + thickness),
            Slab("clamp ring", np.zeros(3), np.array([0.0, 0.0, 1.0]), 0.5 * width),
        ))  # fmt: skip
        mounts = dict(mounts_deg or {})
        return cls(
            design=design,
            solids=weld.solids(part.cap_width, part.cap_height),
            ring=ring,
            ring_radii=(float(radius), float(radius + thickness)),
            ring_width=float(width),
            link_radius=bodies.link_radius,
            link1_start=radius + thickness + bodies.link_radius[0],
            holder=bodies.holder_size(probe),
            index_to_front=min(probe.index_to_front, bodies.holder_size(probe)[0]),
            contact_height=bodies.contact_height,
            mounts_deg=tuple(float(mounts.get(s.value, 0.0)) for s in SIDE_CODES),
            far=min_clearance + NEAR_BAND,
            standoff=float(standoff),
        )

    def holder_box(
        self, q: ArrayLike, side: ArrayLike = 0, *, lift: float = 0.0
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The probe holder's box at configurations ``q``.

        Parameters
        ----------
        q : array_like, shape (n, 4)
            Joint configurations [rad, rad, m, rad].
        side : int or array_like of int, shape (n,)
            Side code of each configuration (its probe mount); code 0 by default.
        lift : float [m]
            How much of the box above the contact face is left out (0: the whole box).

        Returns
        -------
        centre : ndarray, shape (n, 3) [m]
        axes : ndarray, shape (n, 3, 3)
            Rows: the box's unit axes ``x_e`` (along the transducer axis), the beam direction
            and the direction across it.
        half : ndarray, shape (3,) [m]
            Half sizes along those axes.
        """
        qa = np.asarray(q, dtype=float).reshape(-1, 4)
        codes = np.broadcast_to(np.asarray(side, dtype=np.int64), qa.shape[:1])
        return self._box(qa, float(lift), codes)

    def _box(
        self, q: FloatArray, lift: float, side: NDArray[np.int64]
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Centres (n, 3), axes (n, 3, 3) and half sizes (3,) of the holder boxes."""
        length, width, height = self.holder
        point, frame = transducer_frame(self.design, q)
        x_e, y_e, z_e = frame[:, 0], frame[:, 1], frame[:, 2]
        m = np.radians(np.asarray(self.mounts_deg)[side])[:, None]
        beam = np.cos(m) * z_e + np.sin(m) * y_e
        across = np.cos(m) * y_e - np.sin(m) * z_e
        centre = point - 0.5 * (height + lift) * x_e + (self.index_to_front - 0.5 * length) * beam
        half = np.array([0.5 * (height - lift), 0.5 * length, 0.5 * width])
        return centre, np.stack([x_e, beam, across], axis=1), half

    def distances(
        self,
        q: ArrayLike,
        *,
        on_surface: ArrayLike | None = None,
        side: ArrayLike | None = None,
    ) -> FloatArray:
        """The smallest signed distance of each body from the solids, per configuration.

        Parameters
        ----------
        q : array_like, shape (n, 4)
            Joint configurations [rad, rad, m, rad].
        on_surface : array_like of bool, shape (n,), optional
            Where the probe is on the surface (its contact layer exempt); elsewhere it is exempt
            only within ``standoff`` of the part. Nowhere by default.
        side : array_like of int, shape (n,), optional
            Side code of each configuration (for the probe's mount); code 0 by default.

        Returns
        -------
        ndarray, shape (n, 4) [m]
            Columns :data:`BODY_NAMES`; negative inside a solid. Values above
            ``min_clearance + NEAR_BAND`` may be lower bounds.
        """
        qa = np.asarray(q, dtype=float).reshape(-1, 4)
        n = qa.shape[0]
        surf = np.zeros(n, bool) if on_surface is None else np.asarray(on_surface, bool)
        codes = np.zeros(n, np.int64) if side is None else np.asarray(side, np.int64)
        out = np.empty((n, 4))
        for lo in range(0, n, CHUNK):  # in chunks that stay in the cache
            sl = slice(lo, lo + CHUNK)
            out[sl] = self._distances(qa[sl], surf[sl], codes[sl])
        return out

    def nearest_solids(
        self,
        q: ArrayLike,
        *,
        on_surface: ArrayLike | None = None,
        side: ArrayLike | None = None,
    ) -> list[tuple[str, ...]]:
        """The solid each body is nearest to, per configuration (for messages; exact, slow).

        Parameters and defaults as :meth:`distances`. Returns, per configuration, the names of
        the solids nearest to link 1, 2, 3 and the holder (``"clamp ring"`` for the ring).
        """
        qa = np.asarray(q, dtype=float).reshape(-1, 4)
        n = qa.shape[0]
        surf = np.zeros(n, bool) if on_surface is None else np.asarray(on_surface, bool)
        codes = np.zeros(n, np.int64) if side is None else np.asarray(side, np.int64)
        everything = (*self.solids, self.ring)
        each = np.full((len(everything), n, 4), np.inf)
        for k, solid in enumerate(self.solids):
            each[k] = self._measure(qa, surf, codes, (solid,), False)
        each[-1] = self._measure(qa, surf, codes, (), True)
        names = [s.name for s in everything]
        return [tuple(names[k] for k in each[:, i].argmin(axis=0)) for i in range(n)]

    def _distances(
        self, qa: FloatArray, surf: NDArray[np.bool_], codes: NDArray[np.int64]
    ) -> FloatArray:
        return self._measure(qa, surf, codes, self.solids, True)

    def _measure(
        self,
        qa: FloatArray,
        surf: NDArray[np.bool_],
        codes: NDArray[np.int64],
        solids: tuple[Solid, ...],
        ring: bool,
    ) -> FloatArray:
        """Distances (n, 4) of the bodies from ``solids``, and from the ring if ``ring``."""
        n = qa.shape[0]
        out = np.full((n, 4), np.inf)
        if self.standoff > 0.0:  # within the stand-off of the part: the wedge exempt too
            point = transducer_frame(self.design, qa)[0]
            gap = np.min([s.distance(point) for s in self.solids], axis=0)
            surf = surf | (gap <= self.standoff * (1.0 + 1e-6))
        seg = link_segments(self.design, qa, r0=self.link1_start)
        for i, r in enumerate(self.link_radius):
            a, b = seg[:, i, 0], seg[:, i, 1]
            obstacles = solids if i == 0 or not ring else (*solids, self.ring)
            for solid in obstacles:
                # refined only where it could be nearer than a solid measured before
                d = solid.capsule_distance(a, b, r, far=np.minimum(self.far, out[:, i]))
                out[:, i] = np.minimum(out[:, i], d)
        for mask, lift in ((surf, self.contact_height), (~surf, 0.0)):
            rows = np.flatnonzero(mask)
            if rows.size == 0:
                continue
            centre, axes, half = self._box(qa[rows], lift, codes[rows])
            for solid in (*solids, self.ring) if ring else solids:
                d = solid.box_distance(centre, axes, half,
                                       far=np.minimum(self.far, out[rows, 3]))  # fmt: skip
                out[rows, 3] = np.minimum(out[rows, 3], d)
        return out
