"""Tests of the section 3.1 comparison and of ``pipescan paper``.

The segment lengths are recomputed here with scipy's QUADPACK from feet placed by this file's
own implementation of each method (``Delta phi = d / R1``; eq. 25 foot to foot), and the
figures that ``pipescan paper --json`` reports are checked against them.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from pipescan.cli import main
from pipescan.geometry.arclength import ArcLengthMethod
from pipescan.planning.paper import PAPER_PRINTED, PaperCase, compare_spacing_methods

R1, R2, Z0K, D, N = 0.3, 0.35, -0.8, 0.03, 0.006


def _phi(u: float) -> np.ndarray:
    """Eq. 19 as the paper prints it (gamma = 0), with its derivatives by hand."""
    w = math.sqrt(R2**2 - R1**2 + R1**2 * math.sin(u) ** 2)
    dz = R1**2 * math.sin(u) * math.cos(u) / w
    d1 = np.array([-R1 * math.sin(u), R1 * math.cos(u), dz])
    d2 = np.array([-R1 * math.cos(u), -R1 * math.sin(u), (R1**2 * math.cos(2 * u) - dz**2) / w])
    return np.stack([d1, d2])


def _length(u0: float, u1: float) -> float:
    val, _ = quad(
        lambda u: float(np.linalg.norm(_phi(u)[0])), u0, u1, epsabs=0, epsrel=1e-13, limit=200
    )
    return float(val)


def _taylor_feet() -> list[float]:
    feet, u = [0.0], 0.0
    while True:
        for _ in range(5):  # d / N = 5 whole steps of eq. 25
            t, a = _phi(u)
            g = float(np.linalg.norm(t))
            u += (N - float(t @ a) / (2 * g**3) * N * N) / g
        if u >= 2 * math.pi:
            return feet
        feet.append(u)


def _figures(gaps_m: list[float]) -> dict[str, float]:
    g = np.asarray(gaps_m) * 1e3
    e_abs = float(np.max(np.abs(g - D * 1e3)))
    return {
        "segments": g.size,
        "e_abs_mm": e_abs,
        "e_rel_pct": 100 * e_abs / (D * 1e3),
        "std_mm": float(np.std(g)),
        "var_mm2": float(np.var(g)),
    }


@pytest.fixture(scope="module")
def reported() -> dict:
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["paper", "--json"]) == 0
    return json.loads(buf.getvalue())


def test_json_keys(reported: dict) -> None:
    assert set(reported["methods"]) == {"equidistant", "taylor", "exact"}
    for figures in reported["methods"].values():
        assert set(figures) == {"segments", "e_abs_mm", "e_rel_pct", "std_mm", "var_mm2"}


def test_equidistant_figures_recomputed(reported: dict) -> None:
    feet = [k * D / R1 for k in range(100) if k * D / R1 < 2 * math.pi]
    ref = _figures([_length(a, b) for a, b in zip(feet[:-1], feet[1:], strict=True)])
    got = reported["methods"]["equidistant"]
    assert got["segments"] == ref["segments"] == 62
    for key in ("e_abs_mm", "e_rel_pct", "std_mm", "var_mm2"):
        assert got[key] == pytest.approx(ref[key], rel=1e-9), key


def test_taylor_figures_recomputed(reported: dict) -> None:
    feet = _taylor_feet()
    ref = _figures([_length(a, b) for a, b in zip(feet[:-1], feet[1:], strict=True)])
    got = reported["methods"]["taylor"]
    assert got["segments"] == ref["segments"]
    for key in ("e_abs_mm", "e_rel_pct", "std_mm"):
        assert got[key] == pytest.approx(ref[key], rel=1e-6), key
    assert got["var_mm2"] == pytest.approx(ref["var_mm2"], rel=1e-5)


def test_exact_figures_recomputed(reported: dict) -> None:
    perimeter = _length(0.0, 2 * math.pi)
    got = reported["methods"]["exact"]
    assert got["segments"] == math.ceil(perimeter / D) - 1
    assert got["e_abs_mm"] <= 1e-7  # 1e-10 m
    result = compare_spacing_methods().result(ArcLengthMethod.EXACT)
    feet = result.spacing.params
    gaps = [_length(float(a), float(b)) for a, b in zip(feet[:-1], feet[1:], strict=True)]
    assert np.max(np.abs(np.subtract(gaps, D))) <= 1e-10
    assert result.closing_gap_mm == pytest.approx((perimeter - (len(feet) - 1) * D) * 1e3, abs=1e-7)


def test_what_the_paper_prints_and_what_we_get(reported: dict) -> None:
    eq, ty = reported["methods"]["equidistant"], reported["methods"]["taylor"]
    # The paper's Taylor figures (0.005 mm, 0.02 %) are reproduced to the digits it prints ...
    assert round(ty["e_abs_mm"], 3) == PAPER_PRINTED[ArcLengthMethod.TAYLOR].e_abs_mm
    assert round(ty["e_rel_pct"], 2) == PAPER_PRINTED[ArcLengthMethod.TAYLOR].e_rel_pct
    # ... its equidistant ones (4.6 mm, 15.3 %) are not: we measure 4.45 mm, 14.8 %.
    assert round(eq["e_abs_mm"], 2) == 4.45 and round(eq["e_rel_pct"], 1) == 14.8
    # Its "Var(d_i*) = 4.45 mm" is neither our standard deviation nor our variance.
    assert abs(eq["std_mm"] - 4.45) > 1 and abs(eq["var_mm2"] - 4.45) > 1


def test_comparison_is_frozen_and_validated() -> None:
    comp = compare_spacing_methods(PaperCase(phi_start=0.4))
    with pytest.raises(AttributeError):
        comp.case = PaperCase()  # type: ignore[misc]
    assert [r.method for r in comp.results] == list(ArcLengthMethod)
    from pipescan.errors import InputError

    with pytest.raises(InputError, match="equal tee"):
        compare_spacing_methods(PaperCase(r1=0.35, r2=0.35))
    with pytest.raises(InputError, match="must not exceed the spacing"):
        compare_spacing_methods(PaperCase(resolution=0.05))


def test_table_output(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["paper"]) == 0
    out = capsys.readouterr().out
    for word in ("equidistant", "taylor", "exact", "4.6", "15.3", "4.45", "0.005", "0.02"):
        assert word in out


def test_plot_is_written(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from PIL import Image

    target = tmp_path / "errors.png"
    assert main(["paper", "--json", "--plot", str(target)]) == 0
    json.loads(capsys.readouterr().out)
    with Image.open(target) as img:
        assert img.format == "PNG" and img.size[0] > 600 and img.size[1] > 600
    assert [p.name for p in tmp_path.iterdir()] == ["errors.png"]  # no temporary left


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["paper", "--plot", "x.svg"], "must name a .png file"),
        (["paper", "--plot", "/nonexistent-dir/x.png"], "does not exist"),
        (["paper", "--bogus"], "unrecognized arguments"),
    ],
)
def test_cli_bad_input_exit_2(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors exit directly
        code = int(exc.code or 0)
    assert code == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
