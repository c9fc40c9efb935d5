"""Issue 32's platoon laws and actuatorLag from Python: the experiment file's <controller> is
read by the same loader as the command line's (docs/laws.md), so Consensus, Ploeg, PATH,
Flatbed and PlexeACC and the engine lag run as `acc-attack run` runs them, and check reports the
lag's platoon string stability. Run by ctest (python.pytest) with PYTHONPATH=build/python."""
import os

import pytest

import accattack

from test_accattack import _cli_run

SRC = os.environ.get("ACC_ATTACK_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
PLATOON = os.path.join(SRC, "scenarios", "platoon")


def _last_spacing(run, vehicle):
    t = run.trajectories
    return t[t["vehicle"] == vehicle]["spacing_m"].iloc[-1]


def test_consensus_runs_from_python_as_the_cli_runs_it(tmp_path):
    experiment = os.path.join(PLATOON, "experiment_consensus.xml")
    run = accattack.run(experiment)
    summary, traj = _cli_run(tmp_path, experiment)
    assert run.trajectories.equals(traj)
    assert run.summary["asv_mps"] == summary["asv_mps"]
    assert run.summary["collisions"] == []
    # Consensus' spacing 15 m + 0.8 s * 25 m/s after the leader's last change.
    assert _last_spacing(run, "p4") == pytest.approx(35.0, abs=0.01)


def _without_lag(tmp_path, name):
    text = open(os.path.join(PLATOON, name)).read()
    assert ' actuatorLag="0.5"' in text
    text = text.replace(' actuatorLag="0.5"', "")
    text = text.replace('"platoon.sumocfg"', '"%s"' % os.path.join(PLATOON, "platoon.sumocfg"))
    text = text.replace('"attacks/baseline.xml"', '"%s"' % os.path.join(PLATOON, "attacks", "baseline.xml"))
    path = tmp_path / ("unlagged-" + name)
    path.write_text(text)
    return str(path)


def test_actuator_lag_reaches_the_run_from_python(tmp_path):
    # experiment_flatbed.xml sets actuatorLag="0.5": with it the followers settle at 7.5 m,
    # without it Flatbed's -2.4 a feedback is a limit cycle (docs/laws.md, "Flatbed").
    lagged = accattack.run(os.path.join(PLATOON, "experiment_flatbed.xml"), engine="ode", integrator="euler")
    unlagged = accattack.run(_without_lag(tmp_path, "experiment_flatbed.xml"), engine="ode", integrator="euler")
    assert _last_spacing(lagged, "p4") == pytest.approx(7.5, abs=0.01)
    assert abs(_last_spacing(unlagged, "p4") - 7.5) > 1.0


def test_check_reports_the_lag_for_a_platoon_law(tmp_path):
    text = open(os.path.join(PLATOON, "experiment_ploeg.xml")).read()
    text = text.replace('minGap="2.5"', 'minGap="2.5" actuatorLag="0.5"', 1)
    text = text.replace('"platoon.sumocfg"', '"%s"' % os.path.join(PLATOON, "platoon.sumocfg"))
    text = text.replace('"attacks/baseline.xml"', '"%s"' % os.path.join(PLATOON, "attacks", "baseline.xml"))
    lagged = tmp_path / "ploeg-lag.xml"
    lagged.write_text(text)
    baseline = os.path.join(PLATOON, "attacks", "baseline.xml")
    block = accattack.check(baseline, str(lagged))["nominal"]["platoon_string"]
    assert block["actuator_lag_s"] == 0.5
    assert block["string_stable"] is False
    assert "ploegH >= 1.369" in block["note"]
    plain = accattack.check(baseline, os.path.join(PLATOON, "experiment_ploeg.xml"))
    assert plain["nominal"]["platoon_string"]["string_stable"] is True
