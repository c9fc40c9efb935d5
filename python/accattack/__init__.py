"""acc-attack from Python: run experiments, check attacks, sweep studies, step a simulation.

    import accattack
    run = accattack.run("scenarios/paper/experiment.xml",
                        attacks=[accattack.Attack("a", spacing=lambda s: -0.9 * s,
                                                  relative_speed="-0.9*dv",
                                                  vehicles=["v2"], begin=50, end=80)])
    run.summary["asv_mps"], run.trajectories.head()

Errors carry the command line's messages (file:line, the value, what was expected):
accattack.InvalidInput (a ValueError) for bad input, accattack.SimulationError (a
RuntimeError) for a failed run; Ctrl-C stops a run within one step (KeyboardInterrupt).
out= follows the command line's --out rules (docs/failures.md): only a new or empty folder, or
one acc-attack made, is written.
"""
import json
import math
import numbers
import os
import shutil
import tempfile
import weakref

from . import _core

__version__ = _core.version
InvalidInput = _core.InvalidInput
SimulationError = _core.SimulationError

__all__ = ["Attack", "Run", "run", "check", "sweep", "Simulation", "InvalidInput", "SimulationError"]


class Attack:
    """One false-data-injection attack (seed eq. 3.1/3.20), as <attack> in an attack file: every
    keyword is the attack file's attribute of the same name in snake_case (ramp_in is rampIn,
    vtype is vType), and the attack is built by the attack file's own loader, with its rules
    and messages (docs/attacks.md).

    spacing, relative_speed: g1 and g2, each an expression string ("-0.9*s"; g1 may also read
    dv, v and tau, the time since onset, and g2 s, v and tau) or a Python callable of its own
    variable (lambda s: -0.9 * s); type "additive" (s' = s + g1(s)) or "multiplicative"
    (s' = s * g1(s)). relative_speed="consistent": the perceived relative speed is the time
    derivative of the perceived spacing (additive, g1 of s and tau). spacing_table,
    relative_speed_table: piecewise-linear g1(s), g2(dv) as "x0:y0 x1:y1 ..." or [(x0, y0), ...].
    leader_speed, leader_accel: g3(vl), g4(al) on the V2V beacon a CACC receives (expression
    strings or callables). A callable that raises, or returns anything but a finite float,
    stops the run with an error naming the attack, its argument and the time.
    Time profile: ramp_in, ramp_out [s] with ramp_shape "linear" or "smooth", or weight (knots
    tau:w, w in [0, 1]). Targets: exactly one of vehicles (ids), vtype, share (+ seed), count.
    Window [begin, end) in s; schedules: period + duty, or mean_on + mean_off (+ seed), or a
    trigger (trigger_edge, trigger_spacing_below, trigger_speed_below) + duration.
    Message attacks on the V2V channel: message "delay" (message_delay, message_delay_rate),
    "jam" (message_loss), "freeze" or "replay" (message_delay), "eventualStop", the speed and
    position falsifications "constSpeed", "constSpeedOffset", "constPos", "constPosOffset"
    (message_value) and "randomSpeed", "randomSpeedOffset", "randomPos", "randomPosOffset"
    (message_range; a position's as an (x, y) pair or "x,y"), "ghost" (ghost_gap, ghost_decel,
    ghost_mode), and message_from ("predecessor" or "platoonLeader").
    Numbers are int or float (not bool, not str); count and seed are int.
    """

    _keys = ("id", "type", "spacing", "relative_speed", "spacing_table", "relative_speed_table",
             "leader_speed", "leader_accel", "ramp_in", "ramp_out", "ramp_shape", "weight",
             "vehicles", "vtype", "share", "count", "seed", "begin", "end", "period", "duty",
             "mean_on", "mean_off", "trigger_edge", "trigger_spacing_below", "trigger_speed_below",
             "duration", "message", "message_delay", "message_delay_rate", "message_loss",
             "message_from", "message_value", "message_range", "ghost_gap", "ghost_decel",
             "ghost_mode")

    def __init__(self, id, type="additive", *, spacing=None, relative_speed=None, spacing_table=None,
                 relative_speed_table=None, leader_speed=None, leader_accel=None, ramp_in=None,
                 ramp_out=None, ramp_shape=None, weight=None, vehicles=None, vtype=None, share=None,
                 count=None, seed=None, begin=0.0, end=None, period=None, duty=None, mean_on=None,
                 mean_off=None, trigger_edge=None, trigger_spacing_below=None,
                 trigger_speed_below=None, duration=None, message=None, message_delay=None,
                 message_delay_rate=None, message_loss=None, message_from=None, message_value=None,
                 message_range=None, ghost_gap=None, ghost_decel=None, ghost_mode=None):
        self.id, self.type = id, type
        self.spacing, self.relative_speed = spacing, relative_speed
        self.spacing_table, self.relative_speed_table = spacing_table, relative_speed_table
        self.leader_speed, self.leader_accel = leader_speed, leader_accel
        self.ramp_in, self.ramp_out, self.ramp_shape, self.weight = ramp_in, ramp_out, ramp_shape, weight
        self.vehicles, self.vtype, self.share, self.count, self.seed = vehicles, vtype, share, count, seed
        self.begin, self.end = begin, end
        self.period, self.duty, self.mean_on, self.mean_off = period, duty, mean_on, mean_off
        self.trigger_edge, self.duration = trigger_edge, duration
        self.trigger_spacing_below, self.trigger_speed_below = trigger_spacing_below, trigger_speed_below
        self.message, self.message_delay, self.message_delay_rate = message, message_delay, message_delay_rate
        self.message_loss, self.message_from = message_loss, message_from
        self.message_value, self.message_range = message_value, message_range
        self.ghost_gap, self.ghost_decel, self.ghost_mode = ghost_gap, ghost_decel, ghost_mode

    def _as_dict(self):
        return {k: getattr(self, k) for k in self._keys}

    def __repr__(self):
        return "Attack(%r, %r, spacing=%r, relative_speed=%r)" % (self.id, self.type, self.spacing,
                                                                  self.relative_speed)


def _number(name, x):
    """x as a float, or InvalidInput: a real number only (int, float, numpy's; not bool, not str)."""
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise InvalidInput("%s=%r: expected a number (int or float), got %s" % (name, x, type(x).__name__))
    return float(x)


def _attacks_arg(attacks):
    if attacks is None:
        return None
    if isinstance(attacks, (str, os.PathLike)):
        return os.fspath(attacks)
    items = list(attacks)
    for a in items:
        if not isinstance(a, Attack):
            raise TypeError("attacks: expected a file path or a list of accattack.Attack, got %r" % (a,))
    return [a._as_dict() for a in items]


# The keys of summary.json "safety": "vehicles" (one object per ACC vehicle) and "ssm"
# "conflicts" (SUMO's SSM device), in the order acc-attack writes them (docs/metrics.md).
_SAFETY_COLUMNS = ["min_ttc_s", "min_ttc_time_s", "min_perceived_ttc_s", "min_perceived_ttc_time_s",
                   "tet_s", "perceived_tet_s", "tit_s2", "max_drac_mps2", "max_drac_time_s"]
_SSM_COLUMNS = ["ego", "foe", "begin_s", "end_s", "min_ttc_s", "min_ttc_time_s", "min_ttc_type",
                "max_drac_mps2", "max_drac_time_s", "pet_s", "pet_time_s"]


def _frame(rows, columns, dtypes):
    import pandas as pd
    df = pd.DataFrame([[r.get(c) for c in columns] for r in rows], columns=columns)
    return df.astype({c: t for c, t in dtypes.items() if c in df.columns})


class Run:
    """A finished run: .summary (summary.json as a dict), .trajectories and .vehicles (pandas
    DataFrames of trajectories.csv and vehicles.csv), .out (the run folder, or None when the
    run was written to a temporary folder that is gone). With <safety>: .safety (the measures
    per ACC vehicle) and .ssm_conflicts (SUMO's SSM device's conflicts) as DataFrames."""

    def __init__(self, summary, trajectories, vehicles, out):
        self.summary, self.trajectories, self.vehicles, self.out = summary, trajectories, vehicles, out

    @property
    def safety(self):
        """summary.json "safety" "vehicles" as a DataFrame: one row per ACC vehicle (column
        vehicle), min_ttc_s ... max_drac_time_s (NaN where summary.json has null) and, when SUMO's
        SSM device ran, ssm_conflicts. None without <safety>."""
        block = self.summary.get("safety")
        if block is None:
            return None
        items = sorted(block["vehicles"].items())
        columns = ["vehicle"] + _SAFETY_COLUMNS + (["ssm_conflicts"] if block["ssm"] is not None else [])
        rows = [dict(v, vehicle=k) for k, v in items]
        return _frame(rows, columns, dict({c: "float64" for c in _SAFETY_COLUMNS},
                                          vehicle="str", ssm_conflicts="int64"))

    @property
    def ssm_conflicts(self):
        """summary.json "safety" "ssm" "conflicts" (SUMO's sumo/ssm.xml as acc-attack read it) as
        a DataFrame, one row per conflict in the file's order: ego, foe, begin_s, end_s,
        min_ttc_s, min_ttc_time_s, min_ttc_type (SUMO's encounter type, NaN with no TTC),
        max_drac_mps2, max_drac_time_s, pet_s, pet_time_s. Empty when SUMO found none; None when
        its device did not run (no <safety>, ssm="false", a share or vType rule without
        ssm="true", the ODE engine, --connect)."""
        block = self.summary.get("safety")
        if block is None or block["ssm"] is None:
            return None
        numbers = [c for c in _SSM_COLUMNS if c not in ("ego", "foe")]
        return _frame(block["ssm"]["conflicts"], _SSM_COLUMNS,
                      dict({c: "float64" for c in numbers}, ego="str", foe="str"))

    def __repr__(self):
        return "Run(engine=%r, asv_mps=%r, collisions=%d, out=%r)" % (
            self.summary.get("engine"), self.summary.get("asv_mps"),
            len(self.summary.get("collisions", [])), self.out)


def _read_run(folder, summary_text, keep):
    import pandas as pd
    summary = json.loads(summary_text)
    trajectories = pd.read_csv(os.path.join(folder, "trajectories.csv"), keep_default_na=True,
                               dtype={"vehicle": str, "lane": str})
    vehicles = pd.read_csv(os.path.join(folder, "vehicles.csv"), dtype={"vehicle": str})
    return Run(summary, trajectories, vehicles, folder if keep else None)


def _discard(tmp, folder, error=None):
    """Removes a temporary folder, unless `error` says it kept a (partial) run there."""
    if tmp is None:
        return
    if error is not None and folder in str(error) and os.path.isdir(folder):
        return  # "partial run kept in <folder>": it is
    shutil.rmtree(tmp, ignore_errors=True)


def _with_folder(out, body):
    if out is not None:
        return body(os.fspath(out), True)
    tmp = tempfile.mkdtemp(prefix="accattack-")
    folder = os.path.join(tmp, "run")
    try:
        result = body(folder, False)
    except BaseException as e:
        _discard(tmp, folder, e)
        raise
    _discard(tmp, folder)
    return result


def run(experiment, attacks=None, engine="sumo", end=None, out=None, **overrides):
    """Runs an experiment file and returns a Run.

    attacks: an attack file path or a list of Attack (replacing the experiment's <attacks>);
    engine: "sumo" (embedded libsumo), "traci" or "ode"; end: simulated end [s];
    out: the run folder to write (default: a temporary one, removed after reading; a failed run
    whose error says "partial run kept in" that folder keeps it).
    overrides: seed, noise_seed, integrator, dt, rtol (ode), read (sumo), sumo_warnings,
    trajectories ("all", "acc", "attacked", "none"), trajectory_period, force (out may be the
    current folder).
    """
    def body(folder, keep):
        text = _core.run(os.fspath(experiment), _attacks_arg(attacks), engine, end, folder, overrides)
        return _read_run(folder, text, keep)
    return _with_folder(out, body)


def check(attacks, experiment=None):
    """`acc-attack check --json` of an attack file or a list of Attack, as a dict."""
    return json.loads(_core.check(_attacks_arg(attacks),
                                  None if experiment is None else os.fspath(experiment)))


def sweep(study, out=None, jobs=1, resume=False, force=False):
    """Runs a study file (acc-attack sweep) with `jobs` worker processes; returns results.csv
    as a DataFrame. out: the sweep folder to keep (default: a temporary one, removed); force:
    out may be the current folder."""
    import pandas as pd

    def body(folder, keep):
        return pd.read_csv(_core.sweep(os.fspath(study), folder, int(jobs), bool(resume), bool(force)))
    return _with_folder(out, body)


class Simulation:
    """Step a SUMO run from Python (closed-loop attack policies).

        sim = accattack.Simulation("scenarios/paper/experiment.xml")
        obs = sim.observations            # the ACC vehicles at the first step
        while obs is not None:
            for o in obs:                 # o: vehicle, t, s, dv, v, perceived_s, perceived_dv
                if 50 <= o["t"] < 80:
                    sim.set_attack(o["vehicle"], ds=-0.9 * o["s"], ddv=-0.9 * o["dv"])
            obs = sim.step()
        run = sim.close()

    Each observation is the truth at time t, before the controllers act; set_attack sets the
    falsification (offsets added to the sensed spacing and relative speed) of that step;
    step() applies it, advances one step and returns the next observations (None at the end).
    perceived_s/perceived_dv are what the controller was fed at the previous step. close()
    runs the remaining steps without falsification and returns the Run; after a step() that
    raised, it raises SimulationError saying why the simulation had stopped. SUMO only
    (embedded); one at a time in a process (libsumo holds one simulation): a second one, or
    run(engine="sumo") while one is open, raises InvalidInput.
    """

    def __init__(self, experiment, attacks=None, end=None, out=None, engine="sumo", **overrides):
        self._keep = out is not None
        self._tmp = None if self._keep else tempfile.mkdtemp(prefix="accattack-")
        self._folder = os.fspath(out) if self._keep else os.path.join(self._tmp, "run")
        self._run = None
        try:
            self._sim = _core.Simulation(os.fspath(experiment), _attacks_arg(attacks), engine, end,
                                         self._folder, overrides)
        except BaseException as e:
            _discard(self._tmp, self._folder, e)
            raise
        # Never closed: the run is finished and the temporary folder removed when this object
        # is collected (or at exit).
        self._finalizer = weakref.finalize(self, Simulation._abandon, self._sim, self._tmp)
        self.observations = self._sim.current()

    @staticmethod
    def _abandon(sim, tmp):
        try:
            sim.finish()
        except BaseException:
            pass
        _discard(tmp, None)

    def step(self):
        self.observations = self._sim.step()
        return self.observations

    def set_attack(self, vehicle, ds=0.0, ddv=0.0):
        offsets = (_number("set_attack: ds", ds), _number("set_attack: ddv", ddv))
        # A NaN or infinite offset would make a non-finite perceived value, which the step
        # replaces by the true measurement (only counted in summary.json): the attack would
        # silently not act. Refused, as a callable's non-finite return stops the run.
        for name, x in zip(("ds", "ddv"), offsets):
            if not math.isfinite(x):
                raise InvalidInput("set_attack(%r): %s=%r: expected a finite number" % (vehicle, name, x))
        self._sim.set_attack(vehicle, *offsets)

    def close(self):
        if self._run is None:
            try:
                text = self._sim.finish()
                self._run = _read_run(self._folder, text, self._keep)
            except BaseException as e:
                self._finalizer.detach()
                _discard(self._tmp, self._folder, e)
                raise
            self._finalizer()
        return self._run

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            self.close()
        else:  # the block's own error is the one to see
            try:
                self.close()
            except BaseException:
                pass
        return False
