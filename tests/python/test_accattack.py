"""The Python API (issue 15) on real SUMO: run by XML and by callables, the stepping interface,
check, sweep, errors. Run by ctest (python.pytest) with PYTHONPATH=build/python."""
import math
import os
import signal

import pytest

import accattack

SRC = os.environ.get("ACC_ATTACK_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
PAPER = os.path.join(SRC, "scenarios", "paper")
EXPERIMENT = os.path.join(PAPER, "experiment.xml")
CASE3 = os.path.join(PAPER, "attacks", "case3.xml")
CLI_CASE3_ASV = 4.440582215746299  # acc-attack run ... case3.xml: summary.json asv_mps


@pytest.fixture(scope="module")
def case3_xml():
    return accattack.run(EXPERIMENT, attacks=CASE3)


def test_case3_by_xml_gives_the_cli_asv(case3_xml):
    assert case3_xml.summary["asv_mps"] == pytest.approx(CLI_CASE3_ASV, abs=5e-5)
    assert round(case3_xml.summary["asv_mps"], 4) == 4.4406
    assert case3_xml.summary["complete"] is True
    assert case3_xml.out is None  # a temporary folder, gone
    t = case3_xml.trajectories
    assert set(t["vehicle"]) == {"v%d" % i for i in range(1, 11)}
    assert t["time"].max() == pytest.approx(200.0)
    assert len(case3_xml.vehicles) == 10


def test_case3_by_callables_is_the_same_run_to_the_last_bit(case3_xml):
    attack = accattack.Attack("case3", spacing=lambda s: -0.9 * s, relative_speed=lambda dv: -0.9 * dv,
                              vehicles=["v2"], begin=50, end=80)
    run = accattack.run(EXPERIMENT, attacks=[attack])
    assert run.summary["asv_mps"] == case3_xml.summary["asv_mps"]
    assert run.trajectories.equals(case3_xml.trajectories)
    assert run.summary["stealth"]["v2"]["g1"]["expression"] == "python:<lambda>"


def test_expression_strings_in_attack_objects(case3_xml):
    run = accattack.run(EXPERIMENT, attacks=[accattack.Attack("case3", spacing="-0.9*s", relative_speed="-0.9*dv",
                                                              vehicles="v2", begin=50, end=80)])
    assert run.trajectories.equals(case3_xml.trajectories)


def _step_case3(sim):
    """Case 3 set from outside, step by step; every step's observations."""
    obs, seen = sim.observations, []
    while obs is not None:
        seen.append(obs)
        for o in obs:
            if 50 <= o["t"] < 80 and o["has_leader"]:
                sim.set_attack(o["vehicle"], ds=-0.9 * o["s"], ddv=-0.9 * o["dv"])
        obs = sim.step()
    return seen, sim.close()


def test_stepping_the_ode_engine_matches_stepping_sumo():
    # The same session steps either engine: on the paper string, the ODE engine's euler update
    # is SUMO's arithmetic, so observations and trajectories agree to rounding.
    sumo_obs, sumo = _step_case3(accattack.Simulation(EXPERIMENT))
    ode_obs, ode = _step_case3(accattack.Simulation(EXPERIMENT, engine="ode", integrator="euler"))
    assert len(ode_obs) == len(sumo_obs) == 2001
    for a, b in zip(sumo_obs, ode_obs):
        assert [o["vehicle"] for o in a] == [o["vehicle"] for o in b]
        for x, y in zip(a, b):
            assert x["t"] == y["t"]
            for key in ("s", "dv", "v", "perceived_s", "perceived_dv"):
                assert (x[key] is None) == (y[key] is None)
                if x[key] is not None:
                    assert abs(x[key] - y[key]) < 1e-9, (key, x, y)
    assert ode.summary["engine"] == "ode"
    assert ode.summary["acc_vehicles"]["v2"]["attacked_steps"] == 300
    assert ode.summary["asv_mps"] == pytest.approx(sumo.summary["asv_mps"], abs=1e-9)
    diff = (ode.trajectories["speed_mps"] - sumo.trajectories["speed_mps"]).abs().max()
    assert diff < 1e-9


def test_stepping_interface_reproduces_case3(case3_xml):
    sim = accattack.Simulation(EXPERIMENT)
    obs, steps, attacked = sim.observations, 0, 0
    assert [o["vehicle"] for o in obs] == ["v2"]
    while obs is not None:
        for o in obs:
            if 50 <= o["t"] < 80 and o["has_leader"]:
                sim.set_attack(o["vehicle"], ds=-0.9 * o["s"], ddv=-0.9 * o["dv"])
                attacked += 1
        obs = sim.step()
        steps += 1
    run = sim.close()
    assert attacked == 300
    assert steps == 2001  # t = 0 .. 200 s at 0.1 s
    assert run.summary["asv_mps"] == case3_xml.summary["asv_mps"]
    assert run.trajectories.equals(case3_xml.trajectories)


def test_feedback_attack_holds_the_perceived_spacing():
    # A closed-loop policy: keep v2's perceived spacing at 20 m during [50, 80) s.
    with accattack.Simulation(EXPERIMENT, out=None) as sim:
        obs = sim.observations
        while obs is not None:
            for o in obs:
                if 50 <= o["t"] < 80 and o["has_leader"]:
                    sim.set_attack(o["vehicle"], ds=20.0 - o["s"])
            obs = sim.step()
    run = sim.close()
    t = run.trajectories
    v2 = t[(t["vehicle"] == "v2") & (t["attack_active"] == 1)]
    assert len(v2) == 300
    assert (v2["perceived_spacing_m"] - 20.0).abs().max() < 1e-9
    assert run.summary["asv_mps"] > 0.5  # the string is disturbed


def test_run_writes_a_folder_when_asked(tmp_path):
    out = tmp_path / "case3"
    run = accattack.run(EXPERIMENT, attacks=CASE3, out=out, trajectories="acc")
    assert run.out == str(out)
    assert (out / "summary.json").is_file()
    assert set(run.trajectories["vehicle"]) == {"v2"}


def test_ode_engine_and_overrides():
    run = accattack.run(EXPERIMENT, attacks=CASE3, engine="ode", integrator="euler")
    assert run.summary["engine"] == "ode"
    assert run.summary["asv_mps"] == pytest.approx(CLI_CASE3_ASV, abs=1e-9)


def test_check_returns_the_json_verdict():
    j = accattack.check(CASE3)
    assert j["attacks"][0]["stealthy"] is True
    j = accattack.check([accattack.Attack("c4", spacing=lambda s: -2 * s, relative_speed="-2*dv",
                                          vehicles=["v2"], begin=50, end=80)])
    assert j["attacks"][0]["stealthy"] is False


def test_sweep_returns_results(tmp_path):
    study = tmp_path / "study.xml"
    study.write_text('<study experiment="%s" attacks="%s">\n'
                     '  <parameter name="r1" values="-0.9 0"/>\n  <parameter name="r2" values="-0.9"/>\n'
                     '  <engine name="ode"/>\n</study>\n'
                     % (EXPERIMENT, os.path.join(PAPER, "study_linear_attacks.xml")))
    df = accattack.sweep(study, jobs=2)
    assert list(df["r1"]) == [-0.9, 0.0]
    assert (df["status"] == "ok").all()
    assert df["asv_mps"].iloc[0] > df["asv_mps"].iloc[1]


def test_errors_carry_the_cli_messages():
    with pytest.raises(accattack.InvalidInput, match=r"unknown variable 'q' in expression '-0.9\*q'"):
        accattack.run(EXPERIMENT, attacks=[accattack.Attack("x", spacing="-0.9*q", vehicles=["v2"], begin=50, end=80)])
    with pytest.raises(accattack.InvalidInput, match="nope.xml"):
        accattack.run(os.path.join(PAPER, "nope.xml"))
    with pytest.raises(accattack.InvalidInput, match="'v42' is not defined by the scenario"):
        accattack.run(EXPERIMENT, attacks=[accattack.Attack("x", spacing="s", vehicles=["v42"], begin=1, end=2)])
    with pytest.raises(accattack.InvalidInput, match="unknown option colour="):
        accattack.run(EXPERIMENT, colour="red")
    with pytest.raises(ValueError):  # InvalidInput is a ValueError
        accattack.run(EXPERIMENT, engine="carla")
    with pytest.raises(accattack.SimulationError, match="ZeroDivisionError"):
        accattack.run(EXPERIMENT, attacks=[accattack.Attack("z", spacing=lambda s: 1 / 0, vehicles=["v2"],
                                                            begin=50, end=80)])
    with pytest.raises(accattack.InvalidInput, match=r"python:<lambda>\(s = .*\) returned 'x', expected a float"):
        accattack.run(EXPERIMENT, attacks=[accattack.Attack("w", spacing=lambda s: "x", vehicles=["v2"],
                                                            begin=50, end=80)])
    with pytest.raises(TypeError):
        accattack.run(EXPERIMENT, attacks=[42])
    with accattack.Simulation(EXPERIMENT, engine="ode", integrator="rk4") as rk4:
        with pytest.raises(accattack.InvalidInput, match="integrates between samples"):
            rk4.set_attack("v2", ds=1.0)
    sim = accattack.Simulation(EXPERIMENT)
    with pytest.raises(accattack.InvalidInput, match="'v3' is not an ACC vehicle"):
        sim.set_attack("v3", ds=1.0)
    sim.close()


def test_an_abandoned_simulation_neither_hangs_nor_blocks_the_next_run(case3_xml):
    sim = accattack.Simulation(EXPERIMENT)
    for _ in range(10):
        sim.step()
    del sim  # never closed: its run is finished and its thread joined on destruction
    import gc
    gc.collect()
    run = accattack.run(EXPERIMENT, attacks=CASE3)
    assert run.summary["asv_mps"] == case3_xml.summary["asv_mps"]


def test_interpreter_keeps_its_ctrl_c_after_a_run(case3_xml):
    # The run installs its own SIGINT handler; the interpreter's is put back afterwards.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(1000):
            math.sqrt(2.0)
