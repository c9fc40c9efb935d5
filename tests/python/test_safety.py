"""Safety measures from Python (issue 31): summary.json's "safety" block as run.summary has it,
run.safety (per ACC vehicle) and run.ssm_conflicts (SUMO's SSM device) as DataFrames, against
the CLI's own summary.json and SUMO's sumo/ssm.xml read here independently."""
import json
import math
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest

import accattack

SRC = os.environ.get("ACC_ATTACK_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
PAPER = os.path.join(SRC, "scenarios", "paper")
SAFETY = os.path.join(PAPER, "experiment_safety.xml")
CASE5 = os.path.join(PAPER, "attacks", "case5.xml")


def _cli(tmp_path, *args):
    binary = os.environ.get("ACC_ATTACK_BINARY", os.path.join(SRC, "build", "acc-attack"))
    out = tmp_path / "cli"
    r = subprocess.run([binary, "run", *args, "--no-progress", "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return json.loads((out / "summary.json").read_text()), out


def _number(x):
    return math.nan if x is None else float(x)


def _same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


def _ssm_xml(path):
    """SUMO's SSM output, read here with ElementTree (not acc-attack's reader)."""
    rows = []
    for c in ET.parse(path).getroot().iter("conflict"):
        row = {"ego": c.get("ego"), "foe": c.get("foe"),
               "begin_s": float(c.get("begin")), "end_s": float(c.get("end"))}
        for tag, value, time in (("minTTC", "min_ttc_s", "min_ttc_time_s"),
                                 ("maxDRAC", "max_drac_mps2", "max_drac_time_s"),
                                 ("PET", "pet_s", "pet_time_s")):
            e = c.find(tag)
            na = e is None or e.get("value") == "NA"
            row[value] = math.nan if na else float(e.get("value"))
            row[time] = math.nan if na else float(e.get("time"))
            if tag == "minTTC":
                row["min_ttc_type"] = math.nan if na else float(e.get("type"))
        rows.append(row)
    return rows


@pytest.fixture(scope="module")
def case5():
    return accattack.run(SAFETY, attacks=CASE5)


def test_the_safety_block_is_the_clis(case5, tmp_path):
    cli, _ = _cli(tmp_path, SAFETY, "--attacks", CASE5)
    assert case5.summary["safety"] == cli["safety"]
    net = case5.summary["safety"]["network"]
    assert net["acc_vehicles"] == 1 and net["min_ttc_s"] == 0.0  # Case 5 collides
    assert net["ssm_conflicts"] == 2


def test_safety_dataframe_has_the_clis_numbers(case5, tmp_path):
    cli, _ = _cli(tmp_path, SAFETY, "--attacks", CASE5)
    df = case5.safety
    assert list(df["vehicle"]) == sorted(cli["safety"]["vehicles"]) == ["v2"]
    for _, row in df.iterrows():
        want = cli["safety"]["vehicles"][row["vehicle"]]
        for key, value in want.items():
            assert _same(float(row[key]), _number(value)), key
    assert df["tet_s"].iloc[0] == pytest.approx(14.1, abs=0.05)  # docs/metrics.md: Case 5


def test_ssm_conflicts_dataframe_is_sumos_file(case5, tmp_path):
    _, out = _cli(tmp_path, SAFETY, "--attacks", CASE5)
    want = _ssm_xml(out / "sumo" / "ssm.xml")
    df = case5.ssm_conflicts
    assert len(df) == len(want) == 2
    for (_, row), w in zip(df.iterrows(), want):
        for key, value in w.items():
            got = row[key]
            assert got == value if isinstance(value, str) else _same(float(got), value), key
    assert (df["ego"] == "v2").all()
    assert set(df["foe"]) == {"v1", "v3"}
    assert (df["min_ttc_s"] >= 0).all()


def test_without_sumos_device_and_without_safety():
    ode = accattack.run(SAFETY, attacks=CASE5, engine="ode")
    assert ode.ssm_conflicts is None  # no SUMO
    assert "ssm_conflicts" not in ode.safety.columns
    assert list(ode.safety["vehicle"]) == ["v2"]
    plain = accattack.run(os.path.join(PAPER, "experiment.xml"), attacks=CASE5, engine="ode")
    assert plain.safety is None and plain.ssm_conflicts is None
    assert "safety" not in plain.summary


def test_ssm_false_gives_no_conflicts_frame(tmp_path):
    text = open(SAFETY).read()
    text = text.replace('config="paper.sumocfg"', 'config="%s"' % os.path.join(PAPER, "paper.sumocfg"))
    text = text.replace('file="attacks/', 'file="%s/' % os.path.join(PAPER, "attacks"))
    text = text.replace('range="100"', 'range="100" ssm="false"')
    exp = tmp_path / "off.xml"
    exp.write_text(text)
    r = accattack.run(str(exp), attacks=CASE5)
    assert r.ssm_conflicts is None
    assert r.summary["safety"]["network"]["ssm_conflicts"] is None
    assert "ssm_conflicts" not in r.safety.columns


def test_several_embedded_runs_in_one_process(case5, tmp_path):
    """SUMO 1.15 keeps its SSM device's file names across embedded runs of one process: the
    second run with the device aborted the interpreter (main, e8b80a6), and later runs without
    it found an empty sumo/ssm.xml. Each run here has the CLI's conflicts and only its own file."""
    cli, _ = _cli(tmp_path, SAFETY, "--attacks", CASE5)
    plain = accattack.run(os.path.join(PAPER, "experiment.xml"), attacks=CASE5, out=tmp_path / "plain")
    assert not (tmp_path / "plain" / "sumo" / "ssm.xml").exists()
    for k in range(2):
        r = accattack.run(SAFETY, attacks=CASE5, out=tmp_path / ("ssm%d" % k))
        assert r.summary["safety"] == cli["safety"]
        assert os.listdir(tmp_path / ("ssm%d" % k) / "sumo") == ["ssm.xml"]
    after = accattack.run(os.path.join(PAPER, "experiment.xml"), attacks=CASE5, out=tmp_path / "after")
    assert not (tmp_path / "after" / "sumo" / "ssm.xml").exists()
    assert after.trajectories.equals(plain.trajectories)
