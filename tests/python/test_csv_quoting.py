"""Every CSV file acc-attack writes quotes its fields per RFC 4180, so that pandas reads back
exactly what was written even when ids hold commas, double quotes or line breaks (issue 19):
trajectories.csv and vehicles.csv of a run, results.csv of a sweep, roc.csv, and samples.csv of
a dataset. The ids come from the user's files: the ODE engine reads the route file itself (SUMO
refuses such vehicle ids), attack and detector ids and attack-file names are the user's. Runs the
real binary (ctest python.pytest sets ACC_ATTACK_BINARY)."""
import json
import os
import shutil
import subprocess

import pandas as pd
import pytest

SRC = os.environ.get("ACC_ATTACK_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
PAPER = os.path.join(SRC, "scenarios", "paper")
BINARY = os.environ.get("ACC_ATTACK_BINARY", os.path.join(SRC, "build", "acc-attack"))

ACC_ID = 'v,2"y'           # the attacked ACC vehicle
HUMAN_ID = "v3,\"h\""      # a human
ATTACK_ID = 'a,"b\nc'      # comma, quote, line break
DETECTOR_ID = "d1"         # detector ids refuse blanks, commas, quotes (they name files too)
ATTACK_FILE_STEM = 'a,"q'  # the sweep's "attacks" column and roc.csv name the file's stem


def xml_attr(text):
    return (text.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")
            .replace("\n", "&#10;"))


def acc_attack(*args):
    r = subprocess.run([BINARY, *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return r


def read_csv(path):
    # Ids stay strings; an empty cell is "" (not NaN) so that sets of ids compare exactly.
    return pd.read_csv(path, dtype=str, keep_default_na=False)


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    assert os.path.isfile(BINARY), "no acc-attack binary at " + BINARY
    sc = tmp_path_factory.mktemp("quoting")
    for f in ("paper.sumocfg", "paper.net.xml"):
        shutil.copy(os.path.join(PAPER, f), sc / f)
    routes = open(os.path.join(PAPER, "paper.rou.xml")).read()
    routes = routes.replace('id="v2"', 'id="%s"' % xml_attr(ACC_ID))
    routes = routes.replace('id="v3"', 'id="%s"' % xml_attr(HUMAN_ID))
    (sc / "paper.rou.xml").write_text(routes)
    attack = ('<attacks>\n  <attack id="%s" type="additive" spacing="-0.9*s" vehicles="%s" '
              'begin="50" end="80"/>\n</attacks>\n' % (xml_attr(ATTACK_ID), xml_attr(ACC_ID)))
    (sc / "attack.xml").write_text(attack)
    (sc / (ATTACK_FILE_STEM + ".xml")).write_text(attack)
    (sc / "base.xml").write_text("<attacks/>\n")
    (sc / "experiment.xml").write_text(
        '<experiment>\n'
        '  <sumo config="paper.sumocfg" step-length="0.1" end="100"/>\n'
        '  <controller id="ovrv" model="OVRV" sensorRange="1000"/>\n'
        '  <acc vehicles="%s" controller="ovrv"/>\n'
        '  <profile vehicles="v1" speed="21"/>\n'
        '  <attacks file="attack.xml"/>\n'
        '  <metrics asvVehicles="%s %s" asvBegin="50" asvEnd="100" referenceSpeed="21"/>\n'
        '  <noise spacing="0.2" relativeSpeed="0.1" seed="1"/>\n'
        '  <detector id="%s" type="consistency" window="1" sigma="0.3" threshold="8"/>\n'
        '</experiment>\n' % (xml_attr(ACC_ID), xml_attr(ACC_ID), xml_attr(HUMAN_ID), xml_attr(DETECTOR_ID)))
    (sc / "study.xml").write_text(
        '<study experiment="experiment.xml">\n'
        '  <attackFiles values="base.xml %s.xml"/>\n'
        '  <noiseSeeds values="1 2"/>\n'
        '  <engine name="ode"/>\n'
        '</study>\n' % xml_attr(ATTACK_FILE_STEM))
    return sc


def test_run_trajectories_and_vehicles_read_back(scenario, tmp_path):
    out = tmp_path / "run"
    acc_attack("run", str(scenario / "experiment.xml"), "--engine", "ode", "--no-progress", "--out", str(out))
    summary = json.loads((out / "summary.json").read_text())
    t = read_csv(out / "trajectories.csv")
    assert len(t) == summary["trajectory_rows"]
    ids = {"v1", ACC_ID, HUMAN_ID} | {"v%d" % i for i in range(4, 11)}
    assert set(t["vehicle"]) == ids
    assert (t["attack_active"] != "").sum() == len(t[t["vehicle"] == ACC_ID])
    v = read_csv(out / "vehicles.csv")
    assert set(v["vehicle"]) == ids and len(v) == 10
    assert v.set_index("vehicle").loc[ACC_ID, "attack"] == ATTACK_ID
    assert v.set_index("vehicle").loc[HUMAN_ID, "attack"] == ""


def test_sweep_roc_and_dataset_read_back(scenario, tmp_path):
    sweep = tmp_path / "sweep"
    acc_attack("sweep", str(scenario / "study.xml"), "--out", str(sweep))
    results = read_csv(sweep / "results.csv")
    assert len(results) == 4
    assert list(results["attacks"]) == ["base", "base", ATTACK_FILE_STEM, ATTACK_FILE_STEM]
    assert set(results["status"]) == {"ok"}
    assert "detection.%s.max_statistic" % DETECTOR_ID in results.columns

    roc = tmp_path / "roc"
    acc_attack("roc", str(sweep), "--out", str(roc))
    curve = read_csv(roc / "roc.csv")
    assert set(curve["detector"]) == {DETECTOR_ID}
    assert set(curve["attacks"]) == {ATTACK_FILE_STEM}

    ds = tmp_path / "dataset"
    acc_attack("dataset", str(scenario / "study.xml"), "--out", str(ds), "--no-progress")
    manifest = json.loads((ds / "manifest.json").read_text())
    samples = read_csv(ds / "samples.csv")
    assert len(samples) == manifest["samples"]
    assert set(samples["vehicle"]) == {ACC_ID}
    assert set(samples["attack_id"]) == {"", ATTACK_ID}
    assert (samples["label"] == "1").sum() == manifest["attacked_samples"]
