"""The paper's arc-length algorithm (eq. 25): second-order Taylor steps of arc length ``N``.

``n = floor(s / N)`` steps of ``N`` plus one last step of the remainder ``s - n N`` with the same
formula, so that the method converges for any ``N`` (no effect when ``N`` divides ``s``).

References
----------
Paper section 3.1, eqs. 24-26; ``docs/arc-length.md``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from pipescan.errors import ParameterError
from pipescan.geometry.curves.base import Curve

__all__ = ["taylor_parameters", "taylor_increment"]

_MAX_TAYLOR_STEPS = 2_000_000


def taylor_increment(
    curve: Curve, u: NDArray[np.float64], step: NDArray[np.float64]
) -> NDArray[np.float64]:
    """One step of eq. 25: ``Delta u = step/|Phi'| - (Phi'.Phi'') step^2 / (2 |Phi'|^4)``."""
    d1 = curve.d1(u)
    d2 = curve.d2(u)
    g2 = (d1 * d1).sum(axis=-1)
    g = np.sqrt(g2)
    dot = (d1 * d2).sum(axis=-1)
    return (step - dot / (2.0 * g2 * g) * step * step) / g


def _split_steps(
    s: NDArray[np.float64], resolution: float
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Whole steps ``n = floor(s / N)`` and the remainder ``s - n N`` (0 if ``N`` divides ``s``)."""
    n = np.floor(s / resolution)
    rem = s - n * resolution
    # s / N may round onto a neighbouring integer: move the remainder back into [0, N).
    low = rem < 0.0
    n, rem = np.where(low, n - 1, n), np.where(low, rem + resolution, rem)
    high = rem >= resolution * (1.0 - 1e-12)
    n, rem = np.where(high, n + 1, n), np.where(high, rem - resolution, rem)
    rem = np.where(np.abs(rem) <= 1e-12 * resolution, 0.0, rem)
    return n.astype(np.int64), rem


def _backwards(
    u: NDArray[np.float64], du: NDArray[np.float64], step: float, resolution: float
) -> ParameterError:
    i = int(np.flatnonzero(~(du > 0.0))[0]) if np.ndim(du) else 0
    at = float(np.ravel(u)[i])
    return ParameterError(
        "taylor_parameters",
        "resolution",
        resolution,
        f"the taylor method (eq. 25) does not advance from u={at!r} with a step of {step!r} m "
        "(the second-order term outweighs the first): the resolution is too coarse for this "
        "curve; choose a smaller resolution or the exact method",
    )


def taylor_parameters(
    curve: Curve, u_start: float, s: NDArray[np.float64], resolution: float
) -> NDArray[np.float64]:
    """Eq. 25 from ``u_start`` for every target in ``s`` (1-d), sharing one march of steps ``N``."""
    n, rem = _split_steps(s, resolution)
    n_max = int(n.max()) if n.size else 0
    if n_max > _MAX_TAYLOR_STEPS:
        raise ParameterError(
            "taylor_parameters",
            "resolution",
            resolution,
            f"needs {n_max} Taylor steps for s={float(s.max())!r} m (more than "
            f"{_MAX_TAYLOR_STEPS}); choose a larger resolution",
        )
    path = np.empty(n_max + 1)
    u = np.asarray(u_start, dtype=float)
    step = np.asarray(resolution)
    path[0] = u_start
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for k in range(n_max):
            du = taylor_increment(curve, u, step)
            if not du > 0.0:
                raise _backwards(u, du, resolution, resolution)
            u = u + du
            path[k + 1] = u
        base = path[n]
        has_rem = rem > 0.0
        out = base.copy()
        if np.any(has_rem):
            du = taylor_increment(curve, base[has_rem], rem[has_rem])
            if not np.all(du > 0.0):
                raise _backwards(base[has_rem], du, float(rem[has_rem][~(du > 0.0)][0]), resolution)
            out[has_rem] = base[has_rem] + du
    return out
