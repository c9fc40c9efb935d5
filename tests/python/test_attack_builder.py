"""accattack.Attack is built by the attack file's own loader (issue 28 items 12, 16, 17, 19;
issue 30): each keyword is an <attack> attribute, and a run of a Python-built attack is the run
of the same attack written in a file, to the last bit. Callables that raise or return a
non-finite value stop the run with the attack, the argument, the time and the exception."""
import os

import pytest

import accattack

SRC = os.environ.get("ACC_ATTACK_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
PAPER = os.path.join(SRC, "scenarios", "paper", "experiment.xml")
PLATOON = os.path.join(SRC, "scenarios", "platoon", "experiment.xml")
# Its expression CACC reads the beacon's acceleration (SUMO's CACC does not).
PLATOON_AL = os.path.join(SRC, "scenarios", "platoon", "experiment_expression.xml")

RADAR = {"spacing": "-0.5*s"}
WINDOW = {"vehicles": "v2", "begin": 50, "end": 80}
V2V = {"vehicles": "p4", "begin": 40, "end": 100}

# (case, experiment, Python keywords, the same attack's <attack> attributes): one case per
# keyword of accattack.Attack (id, vehicles, begin and end are in every case).
CASES = [
    ("type", PAPER, dict(type="multiplicative", spacing="0.5", **WINDOW),
     'type="multiplicative" spacing="0.5" vehicles="v2" begin="50" end="80"'),
    ("spacing", PAPER, dict(**RADAR, **WINDOW), 'spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("relative_speed", PAPER, dict(relative_speed="-0.5*dv", **WINDOW),
     'relativeSpeed="-0.5*dv" vehicles="v2" begin="50" end="80"'),
    ("spacing_table", PAPER, dict(spacing_table=[(0, 0), (100, -50.5)], **WINDOW),
     'spacingTable="0:0 100:-50.5" vehicles="v2" begin="50" end="80"'),
    ("relative_speed_table", PAPER, dict(relative_speed_table="-10:5 10:-5", **WINDOW),
     'relativeSpeedTable="-10:5 10:-5" vehicles="v2" begin="50" end="80"'),
    ("leader_speed", PLATOON, dict(leader_speed="2", **V2V),
     'leaderSpeed="2" vehicles="p4" begin="40" end="100"'),
    ("leader_accel", PLATOON_AL, dict(leader_accel="1.5", **V2V),
     'leaderAccel="1.5" vehicles="p4" begin="40" end="100"'),
    ("ramp_in", PAPER, dict(ramp_in=10, **RADAR, **WINDOW),
     'rampIn="10" spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("ramp_out", PAPER, dict(ramp_out=7.5, **RADAR, **WINDOW),
     'rampOut="7.5" spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("ramp_shape", PAPER, dict(ramp_in=10, ramp_shape="smooth", **RADAR, **WINDOW),
     'rampIn="10" rampShape="smooth" spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("weight", PAPER, dict(weight=[(0, 0), (10, 1)], **RADAR, **WINDOW),
     'weight="0:0 10:1" spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("vehicles", PAPER, dict(spacing="-0.5*s", vehicles=["v2"], begin=50, end=80),
     'spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("vtype", PAPER, dict(spacing="-0.5*s", vtype="acc", begin=50, end=80),
     'spacing="-0.5*s" vType="acc" begin="50" end="80"'),
    # seed 5 draws v2 (seeds 2, 3, 4 and 7 do not: the case would then falsify nothing).
    ("share", PAPER, dict(spacing="-0.5*s", share=0.5, seed=5, begin=50, end=80),
     'spacing="-0.5*s" share="0.5" seed="5" begin="50" end="80"'),
    ("count", PAPER, dict(spacing="-0.5*s", count=1, begin=50, end=80),
     'spacing="-0.5*s" count="1" begin="50" end="80"'),
    ("begin_end", PAPER, dict(spacing="-0.5*s", vehicles="v2", begin=55.25, end=70.5),
     'spacing="-0.5*s" vehicles="v2" begin="55.25" end="70.5"'),
    ("period_duty", PAPER, dict(period=2, duty=0.5, **RADAR, **WINDOW),
     'period="2" duty="0.5" spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("mean_on_off_seed", PAPER, dict(mean_on=2, mean_off=3, seed=5, **RADAR, **WINDOW),
     'meanOn="2" meanOff="3" seed="5" spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("trigger_edge", PAPER, dict(trigger_edge="road", duration=5, **RADAR, **WINDOW),
     'triggerEdge="road" duration="5" spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("trigger_spacing_below", PAPER, dict(trigger_spacing_below=60, duration=10, **RADAR, **WINDOW),
     'triggerSpacingBelow="60" duration="10" spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    ("trigger_speed_below", PAPER, dict(trigger_speed_below=22, duration=10, **RADAR, **WINDOW),
     'triggerSpeedBelow="22" duration="10" spacing="-0.5*s" vehicles="v2" begin="50" end="80"'),
    # Message attacks on the V2V channel (issue 32).
    ("message", PLATOON, dict(message="replay", message_delay=2, **V2V),
     'message="replay" messageDelay="2" vehicles="p4" begin="40" end="100"'),
    ("message_delay", PLATOON, dict(message="delay", message_delay=0.5, **V2V),
     'message="delay" messageDelay="0.5" vehicles="p4" begin="40" end="100"'),
    ("message_delay_rate", PLATOON, dict(message="delay", message_delay=0.2, message_delay_rate=0.1, **V2V),
     'message="delay" messageDelay="0.2" messageDelayRate="0.1" vehicles="p4" begin="40" end="100"'),
    ("message_loss", PLATOON, dict(message="jam", message_loss=0.5, **V2V),
     'message="jam" messageLoss="0.5" vehicles="p4" begin="40" end="100"'),
    ("message_from", PLATOON, dict(message="freeze", message_from="predecessor", **V2V),
     'message="freeze" messageFrom="predecessor" vehicles="p4" begin="40" end="100"'),
    ("message_value", PLATOON, dict(message="constSpeedOffset", message_value=-3, **V2V),
     'message="constSpeedOffset" messageValue="-3" vehicles="p4" begin="40" end="100"'),
    ("message_range", PLATOON, dict(message="randomSpeedOffset", message_range=2, **V2V),
     'message="randomSpeedOffset" messageRange="2" vehicles="p4" begin="40" end="100"'),
    ("eventual_stop", PLATOON, dict(message="eventualStop", vehicles="p4", begin=40, end=50),
     'message="eventualStop" vehicles="p4" begin="40" end="50"'),
    ("ghost_gap", PLATOON, dict(message="ghost", ghost_gap=-10, **V2V),
     'message="ghost" ghostGap="-10" vehicles="p4" begin="40" end="100"'),
    ("ghost_decel_mode", PLATOON, dict(message="ghost", ghost_decel=3, ghost_mode="replace", **V2V),
     'message="ghost" ghostDecel="3" ghostMode="replace" vehicles="p4" begin="40" end="100"'),
]


def _attack_file(tmp_path, attributes):
    path = tmp_path / "attack.xml"
    if "type=" not in attributes:
        attributes += ' type="additive"'
    path.write_text('<attacks>\n<attack id="a" %s/>\n</attacks>\n' % attributes)
    return str(path)


@pytest.mark.parametrize("case, experiment, keywords, attributes", CASES, ids=[c[0] for c in CASES])
def test_every_keyword_builds_the_attack_of_its_attribute(tmp_path, case, experiment, keywords, attributes):
    # Targets chosen at departure (vType, share, count) need SUMO's departures.
    engine = "sumo" if {"vtype", "share", "count"} & set(keywords) else "ode"
    by_file = accattack.run(experiment, attacks=_attack_file(tmp_path, attributes), engine=engine)
    by_object = accattack.run(experiment, attacks=[accattack.Attack("a", **keywords)], engine=engine)
    assert by_object.trajectories.equals(by_file.trajectories)
    assert by_object.summary["asv_mps"] == by_file.summary["asv_mps"]
    assert by_object.summary["stealth"] == by_file.summary["stealth"]
    # The attack did something (a case that falsified nothing would pass unseen).
    baseline = accattack.run(experiment, engine=engine)
    assert not by_object.trajectories.equals(baseline.trajectories)


def test_the_keywords_are_the_attack_files_attributes():
    """Every <attack> attribute has its keyword (docs/python.md's table)."""
    assert set(accattack.Attack._keys) == {
        "id", "type", "spacing", "relative_speed", "spacing_table", "relative_speed_table",
        "leader_speed", "leader_accel", "ramp_in", "ramp_out", "ramp_shape", "weight", "vehicles",
        "vtype", "share", "count", "seed", "begin", "end", "period", "duty", "mean_on", "mean_off",
        "trigger_edge", "trigger_spacing_below", "trigger_speed_below", "duration", "message",
        "message_delay", "message_delay_rate", "message_loss", "message_from", "message_value",
        "message_range", "ghost_gap", "ghost_decel", "ghost_mode"}
    covered = set()
    for _, _, keywords, _ in CASES:
        covered |= set(keywords)
    assert covered | {"id"} == set(accattack.Attack._keys)


# Bad attacks, as keywords and as attributes: the same rule refuses both, in the same words.
BAD = [
    (dict(period=0), 'period="0"'),
    (dict(period=2, mean_on=1), 'period="2" meanOn="1"'),
    (dict(trigger_edge="road"), 'triggerEdge="road"'),
    (dict(seed=3), 'seed="3"'),
    (dict(ramp_in=-1), 'rampIn="-1"'),
    (dict(ramp_shape="cubic", ramp_in=1), 'rampShape="cubic" rampIn="1"'),
    (dict(weight="0:0 5:2"), 'weight="0:0 5:2"'),
    (dict(spacing_table="0:0"), 'spacingTable="0:0"'),
    (dict(leader_speed="vl/0*0+sqrt(-1)"), 'leaderSpeed="vl/0*0+sqrt(-1)"'),
    (dict(relative_speed="consistent", relative_speed_table="0:0 1:1"),
     'relativeSpeed="consistent" relativeSpeedTable="0:0 1:1"'),
    (dict(type="sideways"), 'type="sideways"'),
    (dict(end=40), 'end="40"'),
    (dict(message="constPos", message_value=100), 'message="constPos" messageValue="100"'),
    (dict(message="ghost", ghost_mode="swap"), 'message="ghost" ghostMode="swap"'),
    (dict(message="randomPos", message_range="-1,2"), 'message="randomPos" messageRange="-1,2"'),
]


def test_a_position_is_an_x_y_pair_or_its_text():
    """message_value / message_range of a position: (x, y) or "x,y", as messageValue="x,y"."""
    for value in [(100, -1.6), [100, -1.6], "100,-1.6"]:
        accattack.check([accattack.Attack("a", message="constPos", message_value=value, vehicles="p4",
                                          begin=40, end=100)])
    with pytest.raises(accattack.InvalidInput, match=r"message_value: \(1, 2, 3\) is not an \(x, y\) pair"):
        accattack.check([accattack.Attack("a", message="constPos", message_value=(1, 2, 3), vehicles="p4",
                                          begin=40, end=100)])


@pytest.mark.parametrize("keywords, attributes", BAD, ids=[b[1] for b in BAD])
def test_the_loaders_rules_and_messages_are_the_attack_files(tmp_path, keywords, attributes):
    base = dict(spacing="-s", vehicles="v2", begin=50, end=80)
    base.update(keywords)
    xml = 'id="a" ' + attributes
    for key, text in (("spacing", 'spacing="-s"'), ("vehicles", 'vehicles="v2"'), ("begin", 'begin="50"'),
                      ("end", 'end="80"')):
        if key not in keywords:
            xml += " " + text
    if "type" not in keywords:
        xml += ' type="additive"'
    path = tmp_path / "bad.xml"
    path.write_text("<attacks>\n<attack %s/>\n</attacks>\n" % xml)
    with pytest.raises(accattack.InvalidInput) as by_file:
        accattack.check(str(path))
    with pytest.raises(accattack.InvalidInput) as by_object:
        accattack.check([accattack.Attack("a", **base)])
    file_prefix = str(path) + ":2: <attack> "
    assert str(by_file.value).startswith(file_prefix)
    assert str(by_object.value).startswith("accattack.Attack #0 'a': ")
    assert str(by_object.value)[len("accattack.Attack #0 'a': "):] == str(by_file.value)[len(file_prefix):]


def test_two_attacks_on_one_vehicle_name_each_other():
    with pytest.raises(accattack.InvalidInput, match=r"^accattack.Attack #1 'b': vehicle 'v2' is already "
                                                     r"attacked by 'a' \(accattack.Attack #0 'a'\)"):
        accattack.check([accattack.Attack("a", spacing="-s", vehicles="v2", begin=50, end=80),
                         accattack.Attack("b", spacing="-s", vehicles="v2", begin=50, end=80)])


# Issue 28 item 19: wrong Python types are named, not cast (nor pybind11's "Unable to cast").
@pytest.mark.parametrize("keywords, message", [
    (dict(ramp_in="10"), r"^accattack.Attack #0 'a': ramp_in='10': expected a number \(int or float\), got str$"),
    (dict(ramp_in=True), r"^accattack.Attack #0 'a': ramp_in=True: expected a number \(int or float\), got bool$"),
    (dict(end="80"), r"end='80': expected a number"),
    (dict(ramp_in=float("inf")), r"ramp_in=inf: expected a finite number"),
    (dict(count=1.0), r"count=1.0: expected an int, got float"),
    (dict(weight=[(0, 0), (10, "1")]), r"weight='1': expected a number"),
    (dict(vehicles=["v2", 3]), r"vehicles: expected a str, got"),
    (dict(spacing=3), r"spacing: expected an expression string or a callable, got int"),
])
def test_wrong_python_types_are_named(keywords, message):
    base = dict(spacing="-s", vehicles="v2", begin=50, end=80)
    base.update(keywords)
    with pytest.raises(accattack.InvalidInput, match=message):
        accattack.run(PAPER, engine="ode", attacks=[accattack.Attack("a", **base)])


def test_set_attack_takes_numbers_only():
    with accattack.Simulation(PAPER, engine="ode") as sim:
        for bad in ("1", True, None):
            with pytest.raises(accattack.InvalidInput, match=r"set_attack: ds=.*: expected a number"):
                sim.set_attack("v2", ds=bad)
        with pytest.raises(accattack.InvalidInput, match=r"set_attack: ddv='0': expected a number"):
            sim.set_attack("v2", ddv="0")
        sim.set_attack("v2", ds=1, ddv=-0.5)  # int and float are numbers


def test_set_attack_refuses_non_finite_offsets():
    # Hostile pass: set_attack(ds=nan) ran, and every such step used the true spacing (the
    # attack did nothing; only nonfinite_perceived_samples counted it), where a callable's NaN
    # stops the run.
    import math
    with accattack.Simulation(PAPER, engine="ode") as sim:
        for kw in ({"ds": math.nan}, {"ds": -math.inf}, {"ddv": math.inf}):
            with pytest.raises(accattack.InvalidInput, match=r"set_attack\('v2'\): (ds|ddv)=.*: expected a finite number"):
                sim.set_attack("v2", **kw)
        sim.set_attack("v2", ds=-1e308, ddv=0.0)  # finite: the falsification it says
        run = sim.close()
    assert run.summary["nonfinite_perceived_samples"] == 0


def _failed_run(attack):
    with pytest.raises(accattack.SimulationError) as e:
        accattack.run(PAPER, engine="ode", attacks=[attack])
    return str(e.value)


# Issue 28 item 12: a callable that returns NaN stopped nothing (the expression form is refused
# at load); now the run stops at the first call, naming the attack, the argument and the time.
def test_a_callable_that_returns_nan_stops_the_run():
    message = _failed_run(accattack.Attack("n", spacing=lambda s: float("nan"), **WINDOW))
    assert message.startswith("attack 'n': python:<lambda>(s = ")
    assert ") returned nan, expected a finite float (at t = 50 s; " in message, message
    message = _failed_run(accattack.Attack("i", relative_speed=lambda dv: float("-inf"), **WINDOW))
    assert ") returned -inf, expected a finite float (at t = 50 s; " in message, message


# Issue 28 item 16: an exception raised mid-run kept neither its type nor its message.
def test_a_callable_that_raises_mid_run_keeps_its_exception():
    calls = []

    def boom(s):
        calls.append(s)
        if len(calls) > 40:
            raise ValueError("boom after %d calls" % (len(calls) - 1))
        return -0.5 * s
    message = _failed_run(accattack.Attack("b", spacing=boom, **WINDOW))
    assert message.startswith("attack 'b': python:boom(s = "), message
    assert "raised ValueError: boom after 40 calls" in message, message
    assert "\n\nAt:\n" in message and "test_attack_builder.py(" in message  # the traceback
    t = float(message.split("(at t = ")[1].split(" s;")[0])
    assert 50 < t < 80, message  # mid-run, inside the window
    # At the first call: the same error.
    first = _failed_run(accattack.Attack("z", spacing=lambda s: 1 / 0, **WINDOW))
    assert first.startswith("attack 'z': python:<lambda>(s = ")
    assert "raised ZeroDivisionError: division by zero" in first and "(at t = 50 s; " in first, first


def test_a_callable_on_the_beacon_is_the_expression_to_the_last_bit():
    """leader_speed / leader_accel take callables of vl / al, as spacing takes one of s."""
    by_text = accattack.run(PLATOON_AL, engine="ode", attacks=[accattack.Attack(
        "v", leader_speed="0.1*vl", leader_accel="1.5", **V2V)])
    by_code = accattack.run(PLATOON_AL, engine="ode", attacks=[accattack.Attack(
        "v", leader_speed=lambda vl: 0.1 * vl, leader_accel=lambda al: 1.5, **V2V)])
    assert by_code.trajectories.equals(by_text.trajectories)
    assert by_code.summary["asv_mps"] == by_text.summary["asv_mps"]


def test_check_of_a_failing_callable_names_its_error():
    """check evaluates callables too: their exception (or non-finite value) is the error, as in a
    run (it said "evaluating g1(s) = 'python:boom' at s = 0.5 failed")."""
    def boom(s):
        raise KeyError("no table entry for %g" % s)
    with pytest.raises(accattack.SimulationError, match=r"^attack 'c': python:boom\(s = [0-9.e+-]+\) raised "
                                                        r"KeyError: 'no table entry for"):
        accattack.check([accattack.Attack("c", spacing=boom, **WINDOW)])
    with pytest.raises(accattack.SimulationError, match=r"returned nan, expected a finite float"):
        accattack.check([accattack.Attack("c", spacing=lambda s: float("nan"), **WINDOW)])
