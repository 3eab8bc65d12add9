"""The ``pipescan fk`` and ``pipescan ik`` commands."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from pipescan.cli import main
from pipescan.kinematics import DEFAULT_HOME, Manipulator
from pipescan.kinematics.inverse import wrap_angle

HOME = ["0", str(math.pi), "0.3", "0"]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_fk_readable(capsys):
    code, out, err = run(capsys, "fk", *HOME)
    assert code == 0 and err == ""
    assert "theta1 =  0.000000000 rad" in out
    assert "d3     =  0.300000000 m" in out
    # rho = a1 - (xk + a4) = 0.30 with d3 straight down
    assert "X      =  0.300000000 m" in out
    assert "Y      =  0.020000000 m" in out
    assert "Z      = -0.300000000 m" in out
    assert "phi    =  3.141592654 rad ( 180.0000 deg)" in out
    assert "singularity: regular" in out and "joint limits: within" in out


def test_fk_json_matches_the_model(capsys):
    q = [0.4, 2.9, 0.5, -0.3]
    code, out, _ = run(capsys, "fk", *map(str, q), "--json")
    assert code == 0
    data = json.loads(out)
    x = Manipulator.default().forward(q)
    assert data["command"] == "fk"
    np.testing.assert_allclose(list(data["x"].values()), x, rtol=0, atol=1e-15)
    assert list(data["q"]) == ["theta1", "theta2", "d3", "theta4"]
    assert list(data["x"]) == ["X", "Y", "Z", "phi"]
    assert data["singularity"] == "regular" and data["within_limits"] is True
    assert data["d3_margin_m"] == pytest.approx(0.5)


def test_fk_reports_limits_and_singularity(capsys):
    code, out, _ = run(capsys, "fk", "0", "3.0", "0", "3.0")
    assert code == 0
    assert "singularity: type2" in out
    assert "joint limits: outside (d3 = 0 outside [0.05, 0.95]; theta4 = 3 outside" in out


def test_ik_single_branch_round_trip(capsys):
    x = [0.55, 0.1, -0.4, 2.8]
    code, out, _ = run(capsys, "ik", *map(str, x), "--json")
    assert code == 0
    data = json.loads(out)
    assert len(data["solutions"]) == 1
    sol = data["solutions"][0]
    assert sol["branch"] == [1, 1]
    q = np.array(list(sol["q"].values()))
    xr = Manipulator.default().forward(q)
    np.testing.assert_allclose(xr[:3], x[:3], atol=1e-14)
    assert abs(wrap_angle(xr[3] - x[3])) < 1e-14
    assert q[2] > 0
    # revolute angles: the 2 pi-equivalents nearest the default home
    for j in (0, 1, 3):
        assert abs(q[j] - DEFAULT_HOME[j]) <= math.pi
    assert "nearest home (0, 2.94159, -, 0.2) [rad]" in run(capsys, "ik", *map(str, x))[1]


def test_ik_takes_the_angles_nearest_the_home_of_its_config(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    cfg.write_text('[weld]\ntype = "branch"\n[motion]\nhome = [6.0, 2.9, 0.3, 0.2]\n')
    x = ["0.55", "0.1", "-0.4", "2.8"]
    code, out, _ = run(capsys, "ik", *x, "--json")
    q_default = json.loads(out)["solutions"][0]["q"]["theta1"]
    code, out, _ = run(capsys, "ik", *x, "--json", "--config", str(cfg))
    assert code == 0
    q1 = json.loads(out)["solutions"][0]["q"]["theta1"]
    assert q1 == pytest.approx(q_default + 2 * math.pi, abs=1e-12) and abs(q1 - 6.0) <= math.pi
    bad = tmp_path / "bad.toml"
    bad.write_text('[weld]\ntype = ["branch"]\n')
    code, out, err = run(capsys, "fk", "0", "3", "0.3", "0", "--config", str(bad))
    assert code == 2 and out == "" and err.count("\n") == 1 and "weld.type" in err


def test_ik_all_branches(capsys):
    x = [0.55, 0.1, -0.4, 2.8]
    code, out, _ = run(capsys, "ik", *map(str, x), "--all", "--json")
    assert code == 0
    sols = json.loads(out)["solutions"]
    assert [s["branch"] for s in sols] == [[1, 1], [1, -1], [-1, 1], [-1, -1]]
    m = Manipulator.default()
    for s in sols:
        q = np.array(list(s["q"].values()))
        np.testing.assert_allclose(m.forward(q)[:3], x[:3], atol=1e-14)
        assert np.sign(q[2]) == s["branch"][1]
    code, out, _ = run(capsys, "ik", *map(str, x), "--all")
    assert code == 0
    assert out.count("branch (sV, sd) = ") == 4
    assert "branch (sV, sd) = (+1, +1)  (the real manipulator):" in out


def test_ik_branch_option_and_negative_numbers(capsys):
    code, out, _ = run(capsys, "ik", "-0.5", "-0.2", "-0.6", "-3.0", "--branch", "-1", "1")
    assert code == 1  # its d3 = 1.044 m is past the slide's 0.95 m
    assert "branch (sV, sd) = (-1, +1):" in out
    assert out.rstrip().endswith(
        "no solution within the joint limits: (-1, +1) d3 = 1.04444 outside [0.05, 0.95]"
    )
    assert "m" in out and "rad" in out and "deg" in out


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["ik", "0", "0", "0", "0"], "is unreachable: X^2 + Y^2 = 0 m^2 < zk^2"),
        (["ik", "0.3", "0.02", "0", str(math.pi)], "is singular, type 2"),
        (["ik", "0.02", "0", "-0.3", "0"], "is singular, type 1"),
        (["fk", "0", "0", "nan", "0"], "Q3 = nan: must be finite"),
        (["ik", "0.5", "0", "inf", "0"], "Z = inf: must be finite"),
        (["ik", "0.5", "0", "0", "0", "--branch", "2", "1"], "'2' is not +1 or -1"),
        (["ik", "0.5", "0", "0", "0", "--all", "--branch", "1", "1"], "give one of them"),
        (["fk", "0", "0", "0"], "the following arguments are required"),
        (["fk", "a", "0", "0", "0"], "Q1 = 'a': not a number; write a number of radians, pi, "),
        (["fk", "0", "pie", "0.3", "0"], "such as pi/2 or -3*pi/4"),
        (["fk", "0", "pi", "pi", "0"], "Q3 = 'pi': not a number; write a number in metres"),
        (["fk", "0", "pi", "0.3", "0", "--deg"], "with --deg angles are degrees: 180, not pi"),
        (["ik", "0.5", "0", "0", "1/0"], "PHI = '1/0': not a number"),
        (["ik", "0.5", "0", "0", "__import__('os')"], "PHI = \"__import__('os')\": not a number"),
        (["ik", "0.5", "0", "0", "pi**2"], "PHI = 'pi**2': not a number"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(capsys, argv, match):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors exit from inside the parser
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and match in err
    assert "Traceback" not in err


def test_console_script_exit_code():
    proc = subprocess.run(
        [sys.executable, "-m", "pipescan", "ik", "0", "0", "0", "0"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stdout == "" and proc.stderr.startswith("pipescan: error: x = ")
    assert proc.stderr.count("\n") == 1


def test_closed_stdout_pipe_is_no_traceback():
    proc = subprocess.Popen(
        [sys.executable, "-m", "pipescan", "ik", "0.55", "0.1", "-0.4", "2.8", "--all"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    proc.stdout.close()  # the reader goes away before anything is written
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 141
    assert "Traceback" not in err and "BrokenPipe" not in err


def test_fk_json_has_no_negative_zeros(capsys):
    import json

    from pipescan.cli import main

    assert main(["fk", "0", "3.141592653589793", "0.3", "0", "--json"]) == 0
    text = capsys.readouterr().out
    assert "-0.0," not in text and "-0.0\n" not in text, text
    info = json.loads(text)
    assert info["transducer_axis"][1] == 0.0


# --------------------------------------------------------------------------------------------
# angles: pi expressions, --deg, and ik's exit 1 when no answer lies within the joint limits
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "value"),
    [("pi", math.pi), ("-pi", -math.pi), ("pi/2", math.pi / 2), ("-3*pi/4", -0.75 * math.pi),
     ("2 * pi - 0.2", 2 * math.pi - 0.2), ("-(pi/3)", -math.pi / 3), ("1e-3", 1e-3)],
)  # fmt: skip
def test_angles_may_be_written_with_pi(capsys, text, value):
    code, out, err = run(capsys, "fk", "0.1", "2.9", "0.4", text, "--json")
    assert code == 0 and err == ""
    assert json.loads(out)["q"]["theta4"] == pytest.approx(value, rel=0, abs=1e-15)


def test_fk_in_degrees_is_fk_in_radians(capsys):
    q = [20.0, 160.0, 0.4, -30.0]  # deg, deg, m, deg
    code, out, _ = run(capsys, "fk", *map(str, q), "--deg", "--json")
    assert code == 0
    deg = json.loads(out)
    rad_q = [q[0] * math.pi / 180, q[1] * math.pi / 180, q[2], q[3] * math.pi / 180]
    code, out, _ = run(capsys, "fk", *map(repr, rad_q), "--json")
    rad = json.loads(out)
    assert deg["angle_unit"] == "deg" and rad["angle_unit"] == "rad"
    assert list(deg["q"].values()) == pytest.approx(q, abs=1e-12)
    for name in ("X", "Y", "Z"):
        assert deg["x"][name] == pytest.approx(rad["x"][name], abs=1e-15)
    assert deg["x"]["phi"] == pytest.approx(rad["x"]["phi"] * 180 / math.pi, abs=1e-12)
    assert deg["x"]["phi"] == pytest.approx(q[1] + q[3], abs=1e-12)  # phi = theta2 + theta4
    code, out, _ = run(capsys, "fk", *map(str, q), "--deg")
    assert "theta2 =  160.000000000 deg ( 2.792526803 rad)" in out
    assert "d3     =  0.400000000 m" in out and "phi    =  130.000000000 deg" in out


def test_ik_in_degrees_round_trips_with_fk(capsys):
    x = [0.55, 0.1, -0.4, 160.0]  # m, m, m, deg
    code, out, _ = run(capsys, "ik", *map(str, x), "--deg", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["within_limits"] is True and data["x"]["phi"] == 160.0
    q = data["solutions"][0]["q"]
    q_rad = [math.radians(q["theta1"]), math.radians(q["theta2"]), q["d3"],
             math.radians(q["theta4"])]  # fmt: skip
    xr = Manipulator.default().forward(q_rad)
    np.testing.assert_allclose(xr[:3], x[:3], atol=1e-12)
    assert abs(wrap_angle(xr[3] - math.radians(x[3]))) < 1e-12
    out = run(capsys, "ik", *map(str, x), "--deg")[1]
    assert "nearest home (0, 168.541, -, 11.4592) [deg]" in out


def test_ik_exits_1_naming_the_limit_each_branch_breaks(capsys):
    # phi = 2.8 deg: theta4 = 176.8 deg on the real branch, past its 149 deg (2.6 rad)
    code, out, err = run(capsys, "ik", "0.55", "0.1", "-0.4", "2.8", "--deg", "--all")
    assert code == 1 and err == ""
    last = out.rstrip().splitlines()[-1]
    assert last.startswith("no solution within the joint limits: (+1, +1) theta4 = 176.816 deg "
                           "outside [-148.969, 148.969] deg; (+1, -1) theta2 = ")  # fmt: skip
    assert "(-1, +1) d3 = 1.22322 outside [0.05, 0.95]" in last
    code, out, _ = run(capsys, "ik", "0.55", "0.1", "-0.4", "2.8", "--deg", "--json")
    assert code == 1 and json.loads(out)["within_limits"] is False
    # one branch within the limits is enough
    code, out, _ = run(capsys, "ik", "0.55", "0.1", "-0.4", "2.8", "--all")
    assert code == 0 and "no solution" not in out


def test_ik_takes_the_turn_of_an_angle_within_its_limits(tmp_path, capsys):
    # theta1 limited to [0.5, 7] rad and home at 0.5: the equivalent nearest home, 0.144 rad,
    # is outside the limits, the next turn on (6.43 rad) within them, and taken
    cfg = tmp_path / "c.toml"
    cfg.write_text('[weld]\ntype = "branch"\n[limits]\nposition_min = [0.5, 1.2, 0.05, -2.6]\n'
                   "position_max = [7.0, 5.1, 0.95, 2.6]\n"
                   "[motion]\nhome = [0.5, 2.9, 0.3, 0.2]\n")  # fmt: skip
    code, out, _ = run(capsys, "ik", "0.55", "0.1", "-0.4", "2.8", "--json", "--config", str(cfg))
    q1 = json.loads(out)["solutions"][0]["q"]["theta1"]
    code0, out0, _ = run(capsys, "ik", "0.55", "0.1", "-0.4", "2.8", "--json")
    assert q1 == pytest.approx(json.loads(out0)["solutions"][0]["q"]["theta1"] + 2 * math.pi)
    assert code == 0 and 0.5 <= q1 <= 7.0
