"""Arc length along a curve, the parameter at a given arc length, and spaced feet.

A weld centreline such as the branch weld (paper eq. 19) is not parametrized by arc length, and
its arc length has no closed form. This package computes

* :func:`arc_length` -- the arc length between two parameters (adaptive Gauss-Legendre
  quadrature of ``|Phi'(u)|``, relative accuracy ``rtol``, vectorized over many intervals),
  and :func:`curve_length`, the length of a whole curve;
* :func:`parameter_at_arc_length` -- the parameter ``u`` reached after travelling ``s`` forward
  from ``u_start``, by one of three :class:`ArcLengthMethod` values (``EQUIDISTANT``, the
  paper's simplified algorithm; ``TAYLOR``, the paper's eq. 25; ``EXACT``, Newton on the
  curve's own cumulative table, error far below 1e-10 m);
* :func:`spacing_parameters` -- feet spaced ``d`` apart along a curve (paper section 3.1),
  with a :class:`SpacingMode` for the closing gap of a closed curve, returned as a frozen
  :class:`Spacing` with the true gaps and the errors ``e_abs``, ``e_rel``.

A curve is *closed* when it has a ``period`` and its interval is exactly one period long;
closed curves wrap (any start parameter, any number of turns). Other curves are *open*: the
start must lie in the interval and a target must not pass the interval's end. The methods and
their accuracy are described in ``docs/arc-length.md``.

Modules: :mod:`~pipescan.geometry.arclength.quadrature` (arc length between parameters),
:mod:`~pipescan.geometry.arclength.taylor` (eq. 25), :mod:`~pipescan.geometry.arclength.inversion`
(the three methods), :mod:`~pipescan.geometry.arclength.spacing` (spaced feet); the
cumulative table and its Newton inversion belong to the curve
(:mod:`pipescan.geometry.curves.arctable`).

References
----------
Paper section 3.1, eqs. 20 (arc length), 24-26 (Taylor algorithm).
"""

from pipescan.geometry.arclength.inversion import ArcLengthMethod, parameter_at_arc_length
from pipescan.geometry.arclength.quadrature import arc_length, curve_length, is_closed
from pipescan.geometry.arclength.spacing import Spacing, SpacingMode, spacing_parameters

__all__ = [
    "ArcLengthMethod",
    "SpacingMode",
    "Spacing",
    "arc_length",
    "parameter_at_arc_length",
    "spacing_parameters",
    "curve_length",
    "is_closed",
]
