"""``pipescan reach``: the config planned at many clamp positions, reach.csv and reach.png."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from matplotlib.colors import to_rgb

from pipescan.cli import main
from pipescan.io.config import example_config
from pipescan.io.config.reach_grid import parse_design_grid, reach_study


def _config(tmp_path, weld_type):
    path = tmp_path / f"{weld_type}.toml"
    path.write_text(example_config(weld_type), encoding="utf-8")
    return path


def test_girth_own_placement_passes_and_one_a_metre_lower_does_not(tmp_path, capsys):
    config = _config(tmp_path, "circumferential")
    out = tmp_path / "out"
    code = main(["reach", str(config), "-o", str(out), "--workers", "1",
                 "--range", "1.0", "--steps", "3"])  # fmt: skip
    assert code == 0, capsys.readouterr().err
    with open(out / "reach.csv", encoding="utf-8", newline="") as fh:
        rows = list(csv.DictReader(fh))
        columns = list(rows[0].keys())
    assert columns == ["weld.z_weld", "ok", "cause"]
    by_z = {round(float(r["weld.z_weld"]), 6): r for r in rows}
    assert set(by_z) == {-1.4, -0.4, 0.6}  # the example's z_weld = -0.4, +- 1 m
    assert by_z[-0.4]["ok"] == "true" and by_z[-0.4]["cause"] == ""
    assert by_z[-1.4]["ok"] == "false" and by_z[-1.4]["cause"] != ""
    png = (out / "reach.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 1000
    assert "of 3 placements pass" in capsys.readouterr().out


def test_bad_design_grid_is_one_line_and_exit_2(tmp_path, capsys):
    config = _config(tmp_path, "circumferential")
    out = tmp_path / "out"
    assert main(["reach", str(config), "-o", str(out), "--design", "a1=0.3:x:4"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--design" in err
    assert not out.exists()


def test_unknown_design_key_is_refused():
    with pytest.raises(Exception, match="not a number key"):
        parse_design_grid("a9=0.1:0.2:3")
    with pytest.raises(Exception, match="not a number key"):
        parse_design_grid("bodies.link_radius=0.01:0.03:3")
    assert parse_design_grid("a1=0.35:0.6:6") == ("design.a1", 0.35, 0.6, 6)


def test_seam_moves_both_ends_and_its_first_foot(tmp_path):
    study = reach_study(_config(tmp_path, "longitudinal"), half_range=0.2, steps=3)
    assert study.columns == ("weld.z_start", "weld.z_end")
    own = study.own_values()
    assert own == (-0.6, -0.3)
    for values in study.placements():
        shift = values[0] - own[0]
        assert values[1] - own[1] == pytest.approx(shift)
        tables = study.tables_at(values)
        assert tables["scan"]["start_angle"] == pytest.approx(-0.6 + shift)
        assert tables["scan"]["spacing"] >= 0.03  # sparse sweeps over the whole seam
        assert tables["motion"]["sample_time"] >= 0.02


def test_tee_grid_varies_height_and_gamma_with_a_design_axis(tmp_path):
    study = reach_study(_config(tmp_path, "branch"), "a1=0.4:0.5:2")
    assert study.columns == ("weld.z0k", "weld.gamma", "design.a1")
    points = study.placements()
    assert len(points) == 9 * 5 * 2
    gammas = sorted({p[1] for p in points})
    assert gammas[0] == pytest.approx(-math.pi / 4) and gammas[-1] == pytest.approx(math.pi / 4)
    heights = sorted({p[0] for p in points})
    assert heights[0] == pytest.approx(-0.8 - 0.4) and heights[-1] == pytest.approx(-0.8 + 0.4)
    assert study.tables_at(points[0])["scan"]["spacing"] >= 0.03


def test_the_map_marks_each_cause_and_draws_a_panel_per_design_value(tmp_path, monkeypatch):
    import pipescan.plotting.reach_map as reach_map

    figures = []
    monkeypatch.setattr(reach_map, "save_figure", lambda fig, path: figures.append(fig) or path)
    x = [-1.0, -0.9, -0.8, -1.0, -0.9, -0.8]
    ok = [False, True, False, False, True, True]
    causes = ["out_of_reach", "", "clearance", "motion.home = [...]: puts holder ...", "", ""]
    reach_map.save_reach_map(tmp_path / "m.png", x, ok, y=[0.0] * 6, own=(-0.9, 0.0),
                             x_label="weld.z0k [m]", y_label="weld.gamma [rad]", causes=causes,
                             panel=[0.4, 0.4, 0.4, 0.5, 0.5, 0.5], panel_label="design.a1",
                             own_panel=0.4)  # fmt: skip
    (fig,) = figures
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in shown] == ["design.a1 = 0.4", "design.a1 = 0.5"]
    first = {tuple(np.round(c.get_offsets()[0], 6)): c for c in shown[0].collections}
    # the out-of-reach placement a red cross, the clearance one an orange triangle
    assert first[(-1.0, 0.0)].get_facecolor()[0][:3] == pytest.approx(to_rgb("tab:red"))
    assert first[(-0.8, 0.0)].get_facecolor()[0][:3] == pytest.approx(to_rgb("tab:orange"))
    second = {tuple(np.round(c.get_offsets()[0], 6)): c for c in shown[1].collections}
    assert second[(-1.0, 0.0)].get_facecolor()[0][:3] == pytest.approx(to_rgb("tab:gray"))
    rings = [c for ax in shown for c in ax.collections if len(c.get_facecolor()) == 0]
    assert len(rings) == 1  # the config's own placement, on its own panel only
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "fails: out of reach" in labels and "fails: clearance" in labels


def test_a_slide_hitting_the_run_pipe_away_from_the_start_fails_the_study_as_the_plan(tmp_path):
    """The study plans the whole weld (sparse sweeps), so a collision far from the scan's start
    fails the config's own placement as ``pipescan plan`` does."""
    cfg = tmp_path / "thick.toml"
    cfg.write_text('[weld]\ntype = "branch"\n[scan]\nsides = ["branch"]\n'
                   '[bodies]\nlink_radius = [0.025, 0.04, 0.012]\n')
    code = main(["reach", str(cfg), "-o", str(tmp_path / "r"), "--range", "0", "--steps", "1",
                 "--workers", "1"])  # fmt: skip
    assert code == 1
    rows = list(csv.DictReader((tmp_path / "r" / "reach.csv").open()))
    assert {r["ok"] for r in rows} == {"false"} and {r["cause"] for r in rows} == {"clearance"}


def test_a_placement_that_puts_home_inside_the_part_is_marked_as_such(tmp_path):
    from pipescan.errors import ConfigError
    from pipescan.io.config import config_from_dict
    from pipescan.io.config.reach_grid import map_cause

    study = reach_study(None, half_range=0.4, steps=2)  # the default tee, weld 0.4 m higher
    high = max(study.placements(), key=lambda v: v[0])
    with pytest.raises(ConfigError) as info:
        config_from_dict(study.tables_at(high))
    line = str(info.value)
    assert line.startswith("motion.home = ") and "inside" in line
    assert map_cause(line) == "home"
    assert map_cause("clearance") == "clearance" and map_cause("weld.r1 = 2: ...") == ""
