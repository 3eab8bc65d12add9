"""Coverage on whole plans, recomputed independently from the written CSV and the config.

The references here do not call the coverage code: the pitch is measured between the CSV's sweep
rows at equal ``v`` (linear interpolation of the sampled points), the volume coverage is a
rasterised area of the weld + HAZ cross-section, and the skew is the beam heading rebuilt from
the CSV's ``q1`` and ``phi``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import polars as pl
import pytest

from pipescan.cli import main

CIRC = """
[weld]
type = "circumferential"
[scan]
span = {span}
{scan}
[probe]
{probe}
[checks]
{checks}
"""


def _plan(tmp_path, text, name="out"):
    cfg = tmp_path / f"{name}.toml"
    cfg.write_text(text)
    out = tmp_path / name
    rc = main(["plan", str(cfg), "--no-plots", "-o", str(out)])
    report = json.loads((out / "report.json").read_text())
    csv = pl.read_csv(out / "trajectory.csv", infer_schema_length=None)
    return rc, report, csv


def _sweeps(csv, side=None):
    rows = csv.filter(pl.col("kind") == "sweep")
    if side is not None:
        rows = rows.filter(pl.col("side") == side)
    out = []
    for seg in rows["segment"].unique(maintain_order=True).to_list():
        r = rows.filter(pl.col("segment") == seg)
        v = r["v"].to_numpy()
        p = r.select("x", "y", "z").to_numpy()
        order = np.argsort(v)
        out.append((v[order], p[order]))
    return out


def _csv_max_pitch(sweeps, closed=False):
    lo = max(s[0][0] for s in sweeps)
    hi = min(s[0][-1] for s in sweeps)
    levels = np.linspace(lo, hi, 41)
    pts = [np.stack([np.interp(levels, v, p[:, i]) for i in range(3)], axis=-1) for v, p in sweeps]
    pairs = list(zip(pts[:-1], pts[1:], strict=True))
    if closed:
        pairs.append((pts[-1], pts[0]))
    return max(float(np.linalg.norm(a - b, axis=-1).max()) for a, b in pairs)


def _raster_coverage(band, t, w, g, e, b1, b2, n=600):
    """Covered fraction of the ROI by a grid count (independent of the exact area code)."""
    half_top = g / 2 + (w - g) / 2 + e
    s = np.linspace(-half_top, half_top, n)
    z = (np.arange(n // 2) + 0.5) * t / (n // 2)
    ss, zz = np.meshgrid(s, z)
    roi = np.abs(ss) <= g / 2 + (w - g) / 2 * (1 - zz / t) + e
    v0, v1 = band
    cov = np.zeros_like(roi)
    for depth in (zz, 2 * t - zz):
        cov |= (ss >= v0 - depth * math.tan(b2)) & (ss <= v1 - depth * math.tan(b1))
    return (roi & cov).sum() / roi.sum()


def test_auto_meander_meets_overlap_and_volume_measured_from_the_csv(tmp_path):
    rc, report, csv = _plan(tmp_path, CIRC.format(span=0.6, scan="", probe="", checks=""))
    assert rc == 0, report["violations"]
    side = report["coverage"]["sides"]["above"]
    sweeps = _sweeps(csv)
    assert side["stations"] == len(sweeps) >= 3
    f, overlap = 0.0127, 0.10
    measured = _csv_max_pitch(sweeps)
    assert measured <= f * (1 - overlap) * (1 + 1e-3)
    assert measured == pytest.approx(side["max_pitch_m"], rel=2e-3)
    assert side["min_overlap"] == pytest.approx(1 - side["max_pitch_m"] / f, abs=1e-12)
    # Volume: each sweep's band of v, a rasterised cross-section (20 mm wall, 60 deg).
    vols = [_raster_coverage((v[0], v[-1]), 0.020, 0.026, 0.002, 0.006, *[math.radians(60)] * 2)
            for v, _ in sweeps]  # fmt: skip
    assert min(vols) == pytest.approx(side["volume_min"], abs=5e-3)
    assert side["volume_min"] >= 1.0 - 1e-6


def test_a_step_above_the_footprint_fails_on_overlap(tmp_path):
    rc, report, _ = _plan(
        tmp_path, CIRC.format(span=0.6, scan="spacing = 0.02", probe="", checks="")
    )
    assert rc == 1
    bad = [v for v in report["violations"] if v["check"] == "overlap"]
    assert len(bad) == 1 and bad[0]["side"] == "above"
    assert bad[0]["value"] == pytest.approx(1 - report["coverage"]["sides"]["above"]
                                            ["max_pitch_m"] / 0.0127)  # fmt: skip
    assert bad[0]["value"] < 0  # a bare strip


def test_too_short_a_sweep_fails_on_volume_coverage(tmp_path):
    rc, report, _ = _plan(
        tmp_path, CIRC.format(span=0.3, scan="sweep_length = 0.03", probe="", checks="")
    )
    assert rc == 1
    bad = [v for v in report["violations"] if v["check"] == "volume_coverage"]
    assert len(bad) == 1 and bad[0]["value"] < 0.9


def _skew_from_csv(csv, toward, mount_deg):
    rows = csv.filter(pl.col("kind") == "sweep")
    q1, phi = rows["q1"].to_numpy(), rows["phi"].to_numpy()
    p = rows.select("x", "y", "z").to_numpy()
    c1, s1 = np.cos(q1), np.sin(q1)
    z_e = np.stack([c1 * np.sin(phi), s1 * np.sin(phi), np.cos(phi)], axis=-1)
    y_e = np.stack([-s1, c1, 0 * q1], axis=-1)
    sig = math.radians(mount_deg)
    h = math.cos(sig) * z_e + math.sin(sig) * y_e
    n = toward(p)["normal"]
    h -= np.sum(h * n, axis=-1, keepdims=True) * n
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    cosang = np.clip(np.sum(h * toward(p)["toward"], axis=-1), -1, 1)
    return float(np.degrees(np.arccos(cosang)).max())


def test_seam_with_the_beam_along_the_weld_fails_on_skew(tmp_path):
    text = """
[weld]
type = "longitudinal"
[scan]
span = 0.1
sides = ["cw"]
[probe]
skew_deg = {skew}
"""
    rc, report, csv = _plan(tmp_path, text.format(skew=0), "fixed")
    assert rc == 1
    bad = [v for v in report["violations"] if v["check"] == "skew"]
    assert len(bad) == 1 and bad[0]["value"] > 80

    def toward_cw(p):  # the cw side lies at smaller azimuths: toward the seam = increasing
        r = np.linalg.norm(p[:, :2], axis=-1, keepdims=True)
        radial = np.concatenate([p[:, :2] / r, 0 * r], axis=-1)
        tangent = np.stack([-p[:, 1], p[:, 0], 0 * p[:, 0]], axis=-1) / r
        return {"normal": -radial, "toward": tangent}

    skew = report["coverage"]["sides"]["cw"]["skew_max_deg"]
    assert _skew_from_csv(csv, toward_cw, 0) == pytest.approx(skew, abs=0.05)
    rc, report, csv = _plan(tmp_path, text.format(skew='"auto"'), "auto")
    side = report["coverage"]["sides"]["cw"]
    assert side["mount_deg"] == 90 and side["skew_max_deg"] < 1.0, report["violations"]
    assert _skew_from_csv(csv, toward_cw, 90) == pytest.approx(side["skew_max_deg"], abs=0.05)
