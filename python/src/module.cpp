// accattack._core: the Python API's bridge to the C++ library (pybind11). The Python layer
// (accattack/__init__.py) turns its results into dicts and pandas DataFrames.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <exception>
#include <filesystem>

#include "check/check.h"
#include "engine/engine_factory.h"
#include "io/attack_loader.h"
#include "io/experiment.h"
#include "io/xml_file.h"
#include "study/study.h"
#include "session/run.h"
#include "session/run_options.h"
#include "session/run_session.h"
#include "study/sweep.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/json_text.h"

#include "embedded_sumo_claim.h"

namespace py = pybind11;
using namespace accattack;

namespace {

// A Ctrl-C that acc-attack's handler saw also trips the interpreter's: Python code that runs
// (an attack's callable, the loop around a Simulation) raises KeyboardInterrupt at once, a
// sleep in it is cut short. PyErr_SetInterruptEx is async-signal-safe.
void ForwardToPython(int signal_number) {
  if (signal_number == SIGINT) PyErr_SetInterruptEx(SIGINT);
}

// The interpreter's own record of that Ctrl-C, once the run has reported it (as
// KeyboardInterrupt from Interrupted): it must not raise a second time. GIL held.
void ConsumePythonInterrupt() {
  if (PendingSignal() != 0 && PyErr_CheckSignals() != 0) PyErr_Clear();
}

// acc-attack's SIGINT/SIGTERM handlers while a run is on (a Ctrl-C stops it within one step,
// whatever the engine); the interpreter's are put back afterwards, so Ctrl-C raises
// KeyboardInterrupt again.
class SignalGuard {
 public:
  SignalGuard() {
    sigaction(SIGINT, nullptr, &int_);
    sigaction(SIGTERM, nullptr, &term_);
    ClearPendingSignal();  // a signal an earlier run left is not this run's
    InstallInterruptHandlers();
    forwarder_ = SetInterruptForwarder(&ForwardToPython);
  }
  ~SignalGuard() { Restore(); }
  // Puts the interpreter's handlers back (once).
  void Restore() {
    if (restored_) return;
    restored_ = true;
    SetInterruptForwarder(forwarder_);
    sigaction(SIGINT, &int_, nullptr);
    sigaction(SIGTERM, &term_, nullptr);
    ConsumePythonInterrupt();
    ClearPendingSignal();
  }

 private:
  struct sigaction int_ {}, term_ {};
  InterruptForwarder forwarder_ = nullptr;
  bool restored_ = false;
};

// A Python str as UTF-8 text, or InvalidInput naming `what` (a str with lone surrogates, e.g.
// bytes decoded with surrogateescape, has no UTF-8 form).
std::string Text(const py::handle& value, const std::string& what) {
  if (!py::isinstance<py::str>(value)) {
    throw InvalidInput(what + ": expected a str, got " + py::str(value.get_type()).cast<std::string>());
  }
  Py_ssize_t size = 0;
  const char* utf8 = PyUnicode_AsUTF8AndSize(value.ptr(), &size);
  if (utf8 == nullptr) {
    PyErr_Clear();
    throw InvalidInput(what + ": " + py::repr(value).cast<std::string>() +
                       " is not valid UTF-8 text (it holds a lone surrogate such as '\\udcff')");
  }
  return std::string(utf8, static_cast<size_t>(size));
}

// Ctrl-C while a callable ran, seen by the interpreter's handler (it is acc-attack's only while
// SUMO runs): the run stops at this step, as after acc-attack's own handler.
[[noreturn]] void StopForKeyboardInterrupt() {
  NotePendingSignal(SIGINT);
  throw Interrupted(SIGINT);
}

// Runs the interpreter's signal handlers now: a callable that spent long in C code (which does
// not look at signals) returns with the Ctrl-C still pending.
void CheckPythonSignals() {
  if (PyErr_CheckSignals() == 0) return;
  py::error_already_set e;
  if (e.matches(PyExc_KeyboardInterrupt)) StopForKeyboardInterrupt();
  throw e;
}

// A Python callable g(x) as an Expression; the GIL is taken for each call (the stepping
// interface evaluates it on the engine's thread). A Ctrl-C during a call stops the run at the
// step of that call.
Expression FromCallable(const py::object& f, const std::string& name, const std::string& variable) {
  // Released with the GIL held, whichever thread drops the last reference.
  std::shared_ptr<py::object> guarded(new py::object(f), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
  std::string text = "python:" + name;
  return Expression::FromFunction(
      [guarded, text, variable](double x) {
        py::gil_scoped_acquire gil;
        py::object y;
        try {
          y = (*guarded)(x);
        } catch (py::error_already_set& e) {
          if (e.matches(PyExc_KeyboardInterrupt)) StopForKeyboardInterrupt();
          throw;
        }
        CheckPythonSignals();
        try {
          return y.cast<double>();
        } catch (const py::cast_error&) {
          throw InvalidInput(text + "(" + variable + " = " + FormatNumber(x) + ") returned " +
                             py::repr(y).cast<std::string>() + ", expected a float");
        }
      },
      text, variable);
}

// Knots as "x0:y0 x1:y1" or a sequence of (x, y) pairs.
PiecewiseLinear Knots(const py::object& o, const char* key, PiecewiseLinear::Outside outside) {
  std::vector<double> x, y;
  if (py::isinstance<py::str>(o)) {
    for (const auto& w : SplitIds(Text(o, key))) {
      const size_t colon = w.find(':');
      size_t a = 0, b = 0;
      try {
        if (colon == std::string::npos) throw std::invalid_argument(w);
        x.push_back(std::stod(w.substr(0, colon), &a));
        y.push_back(std::stod(w.substr(colon + 1), &b));
      } catch (const std::exception&) {
        a = 0;
      }
      if (colon == std::string::npos || a != colon || b != w.size() - colon - 1) {
        throw InvalidInput(std::string(key) + ": '" + w + "' is not a knot x:y of two numbers");
      }
    }
  } else {
    for (const auto& item : o) {
      const py::sequence pair = item.cast<py::sequence>();
      if (pair.size() != 2) throw InvalidInput(std::string(key) + ": expected (x, y) pairs");
      x.push_back(pair[0].cast<double>());
      y.push_back(pair[1].cast<double>());
    }
  }
  return PiecewiseLinear(std::move(x), std::move(y), outside, key);
}

// rampIn/rampOut/rampShape/weight of an accattack.Attack.
TimeProfile ProfileOf(const py::dict& a) {
  TimeProfile p;
  if (a.contains("ramp_in") && !a["ramp_in"].is_none()) p.ramp_in_s = a["ramp_in"].cast<double>();
  if (a.contains("ramp_out") && !a["ramp_out"].is_none()) p.ramp_out_s = a["ramp_out"].cast<double>();
  if (a.contains("ramp_shape") && !a["ramp_shape"].is_none()) {
    const std::string shape = Text(a["ramp_shape"], "ramp_shape");
    if (shape != "linear" && shape != "smooth") {
      throw InvalidInput("ramp_shape='" + shape + "', expected 'linear' or 'smooth'");
    }
    p.shape = shape == "linear" ? TimeProfile::Shape::kLinear : TimeProfile::Shape::kSmooth;
  }
  if (a.contains("weight") && !a["weight"].is_none()) {
    p.weight.push_back(Knots(a["weight"], "weight", PiecewiseLinear::Outside::kHold));
  }
  p.Validate();
  return p;
}

std::optional<Expression> Function(const py::dict& a, const char* key, const char* variable,
                                   const std::map<std::string, double>& constants) {
  const std::string table_key = std::string(key) + "_table";
  const bool has_table = a.contains(table_key.c_str()) && !a[table_key.c_str()].is_none();
  if (has_table) {
    if (a.contains(key) && !a[key].is_none()) {
      throw InvalidInput(std::string("gives both ") + key + "= and " + table_key + "=: use one");
    }
    PiecewiseLinear t = Knots(a[table_key.c_str()], table_key.c_str(), PiecewiseLinear::Outside::kExtend);
    const std::string text = "table(" + t.Text() + ")";
    return Expression::Table(std::move(t), text, variable);
  }
  if (!a.contains(key) || a[key].is_none()) return std::nullopt;
  const py::object f = a[key];
  const std::vector<std::string> extra =
      std::string(variable) == "s" ? std::vector<std::string>{"dv", "v", "tau"}
                                   : std::vector<std::string>{"s", "v", "tau"};
  if (py::isinstance<py::str>(f)) return Expression::Compile(Text(f, key), variable, constants, extra);
  if (!PyCallable_Check(f.ptr())) {
    throw InvalidInput(std::string(key) + ": expected an expression string in " + variable +
                       " or a callable g(" + variable + "), got " + py::str(f.get_type()).cast<std::string>());
  }
  std::string name = py::hasattr(f, "__name__") ? Text(py::str(f.attr("__name__")), "__name__") : "callable";
  return FromCallable(f, name, variable);
}

double Number(const py::dict& a, const char* key, double fallback) {
  if (!a.contains(key) || a[key].is_none()) return fallback;
  return a[key].cast<double>();
}

// An accattack.Attack's selector: exactly one of vehicles=, vtype=, share=, count=.
AttackTargets TargetsOf(const py::dict& a, const std::vector<std::string>& vehicles, long seed) {
  const bool vtype = a.contains("vtype") && !a["vtype"].is_none();
  const bool share = a.contains("share") && !a["share"].is_none();
  const bool count = a.contains("count") && !a["count"].is_none();
  const int selectors = !vehicles.empty() + vtype + share + count;
  if (selectors != 1) {
    throw InvalidInput("needs exactly one of vehicles=, vtype=, share=, count= (has " +
                       std::to_string(selectors) + ")");
  }
  if (vtype) return VTypeTargets{Text(a["vtype"], "vtype")};
  if (share) {
    const double x = a["share"].cast<double>();
    if (!(x >= 0.0 && x <= 1.0)) throw InvalidInput("share=" + FormatNumber(x) + ", expected [0, 1]");
    return ShareTargets{x, seed};
  }
  if (count) {
    const long n = a["count"].cast<long>();
    if (n < 0) throw InvalidInput("count=" + std::to_string(n) + ", expected >= 0");
    return CountTargets{n};
  }
  return ListedTargets{};
}

// An accattack.Attack's schedule: periodic (period=, duty=), random (mean_on=, mean_off=),
// else fixed.
AttackSchedule ScheduleOf(const py::dict& a, long seed) {
  const double period = Number(a, "period", 0.0);
  const double mean_on = Number(a, "mean_on", 0.0);
  if (period > 0.0) return PeriodicSchedule{period, Number(a, "duty", 1.0)};
  if (mean_on > 0.0) return RandomSchedule{mean_on, Number(a, "mean_off", 0.0), seed};
  return FixedSchedule{};
}

// accattack.Attack objects (as dicts) into an AttackSet, checked as the attack file loader
// checks a file.
AttackSet AttacksFrom(const py::list& list) {
  AttackSet set;
  std::map<std::string, std::string> attacked;  // vehicle -> attack id
  for (size_t i = 0; i < list.size(); ++i) {
    const py::dict a = list[i].cast<py::dict>();
    std::string id;
    try {
      id = a.contains("id") ? Text(a["id"], "id") : "";
    } catch (const InvalidInput& e) {
      throw InvalidInput("accattack.Attack #" + std::to_string(i) + ": " + e.what());
    }
    const std::string where = "accattack.Attack #" + std::to_string(i) + " '" + id + "'";
    try {
      if (id.empty()) throw InvalidInput("id: expected a non-empty name");
      for (const auto& other : set.attacks) {
        if (other->id() == id) throw InvalidInput("duplicate attack id '" + id + "'");
      }
      const std::string type_name = a.contains("type") ? Text(a["type"], "type") : "additive";
      AttackType type;
      if (type_name == "additive") {
        type = AttackType::kAdditive;
      } else if (type_name == "multiplicative") {
        type = AttackType::kMultiplicative;
      } else {
        throw InvalidInput("type=\"" + type_name + "\", expected additive or multiplicative");
      }
      const bool consistent = a.contains("relative_speed") && py::isinstance<py::str>(a["relative_speed"]) &&
                              Text(a["relative_speed"], "relative_speed") == "consistent";
      auto g1 = Function(a, "spacing", "s", {});
      std::optional<Expression> g2;
      if (!consistent) g2 = Function(a, "relative_speed", "dv", {});
      if (!g1 && !g2) throw InvalidInput("falsifies nothing: give spacing= and/or relative_speed=");
      const TimeProfile profile = ProfileOf(a);
      TimeWindow w{Number(a, "begin", 0.0), Number(a, "end", INFINITY)};
      std::vector<std::string> vehicles;
      if (a.contains("vehicles") && !a["vehicles"].is_none()) {
        const py::object v = a["vehicles"];
        if (py::isinstance<py::str>(v)) {
          vehicles = SplitIds(Text(v, "vehicles"));
        } else {
          for (const auto& item : v) vehicles.push_back(Text(item, "vehicles"));
        }
      }
      const long seed = a.contains("seed") && !a["seed"].is_none() ? a["seed"].cast<long>() : 0;
      const AttackTargets tg = TargetsOf(a, vehicles, seed);
      const AttackSchedule sched = ScheduleOf(a, seed);
      if (!(std::isfinite(w.begin))) throw InvalidInput("begin=" + FormatNumber(w.begin) + ", expected a finite time");
      if (std::holds_alternative<FixedSchedule>(sched) || std::holds_alternative<PeriodicSchedule>(sched)) {
        if (!std::isfinite(w.end)) throw InvalidInput("end: required (a finite time) for a fixed or periodic attack");
      }
      if (!(w.end > w.begin)) {
        throw InvalidInput("end=" + FormatNumber(w.end) + " must be greater than begin=" + FormatNumber(w.begin));
      }
      for (const auto& v : vehicles) {
        auto [it, fresh] = attacked.emplace(v, id);
        if (!fresh) throw InvalidInput("vehicle '" + v + "' is already attacked by '" + it->second + "'");
      }
      auto attack = std::make_unique<SensorAttack>(id, type, std::move(g1), std::move(g2), w, vehicles);
      attack->SetTargets(tg);
      attack->SetSchedule(sched);
      attack->SetProfile(profile);
      attack->SetConsistent(consistent);
      set.attacks.push_back(std::move(attack));
      set.where.push_back(where);
    } catch (const InvalidInput& e) {
      throw InvalidInput(where + ": " + e.what());
    } catch (const py::cast_error& e) {
      throw InvalidInput(where + ": " + e.what());
    }
  }
  set.file = "(accattack.Attack objects)";
  return set;
}

struct RunRequest {
  std::string experiment;
  py::object attacks;  // None, a path, or a list of attack dicts
  std::string engine = "sumo";
  std::optional<double> end;
  std::string out;
  py::dict options;
};

Experiment ExperimentOf(const RunRequest& r) {
  std::optional<std::filesystem::path> file;
  const bool list = !r.attacks.is_none() && py::isinstance<py::list>(r.attacks);
  if (!r.attacks.is_none() && !list) file = Text(py::str(r.attacks), "attacks");
  Experiment exp = LoadExperiment(r.experiment, file);
  if (list) ReplaceAttacks(exp, AttacksFrom(r.attacks.cast<py::list>()));
  const auto opt = [&](const char* k) -> py::object {
    return r.options.contains(k) ? py::object(r.options[k]) : py::object(py::none());
  };
  for (const char* key : {"seed", "noise_seed"}) {
    const py::object v = opt(key);
    if (v.is_none()) continue;
    if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v)) {
      throw InvalidInput(std::string(key) + "=" + py::repr(v).cast<std::string>() + ": expected an int");
    }
    (std::string(key) == "seed" ? exp.seed : exp.noise.seed) = v.cast<long>();
  }
  return exp;
}

// One entry of **overrides (seed and noise_seed are the experiment's, see ExperimentOf).
void ApplyOption(const std::string& key, const py::handle& v, EngineArgs& e, RunOptions& o) {
  if (key == "force") {
    o.force = v.cast<bool>();
  } else if (key == "integrator") {
    e.integrator = Text(v, "integrator");
  } else if (key == "dt") {
    e.dt = v.cast<double>();
  } else if (key == "rtol") {
    e.rtol = v.cast<double>();
  } else if (key == "read") {
    e.read = Text(v, "read");
  } else if (key == "sumo_warnings") {
    e.sumo_warnings = v.cast<bool>();
  } else if (key == "trajectories") {
    o.trajectories = ParseTrajectoryFilter(Text(v, "trajectories"));
  } else if (key == "trajectory_period") {
    o.trajectory_period = v.cast<double>();
  } else {
    throw InvalidInput("unknown option " + key + "= (expected seed, noise_seed, integrator, dt, rtol, read, "
                       "sumo_warnings, trajectories, trajectory_period, force)");
  }
}

std::pair<EngineArgs, RunOptions> OptionsOf(const RunRequest& r) {
  EngineArgs e;
  e.engine = r.engine;
  RunOptions o;
  o.out_dir = r.out;
  o.end_override = r.end;
  o.command_line = "python: accattack.run(" + r.experiment + ")";
  for (const auto& [k, v] : r.options) {
    const std::string key = Text(py::str(k), "option");
    if (key == "seed" || key == "noise_seed") continue;
    try {
      ApplyOption(key, v, e, o);
    } catch (const py::cast_error&) {
      throw InvalidInput(key + "=" + py::repr(v).cast<std::string>() + ": not of the type this option takes");
    }
  }
  if (e.engine != "sumo" && e.engine != "traci" && e.engine != "ode") {
    throw InvalidInput("engine=\"" + e.engine + "\", expected sumo, traci or ode");
  }
  return {e, o};  // the engine arguments are checked once, by MakeEngine
}

std::string Run(const RunRequest& r) {
  Experiment exp = ExperimentOf(r);
  auto [e, o] = OptionsOf(r);
  std::optional<EmbeddedSumoClaim> claim;
  if (e.engine == "sumo") claim.emplace("accattack.run('" + r.experiment + "')");
  SignalGuard guard;
  return DumpJson(RunExperiment(exp, e, o));
}

// The stepping interface: the run session itself, stepped from Python (no thread), on any
// engine. The observations are those of the sensed step; set_attack's offsets apply to it at
// the next step(). On engine "sumo" it holds the embedded SUMO (EmbeddedSumoClaim) until its
// run has ended.
class Simulation {
 public:
  explicit Simulation(RunRequest r) : exp_(ExperimentOf(r)) {
    auto [e, o] = OptionsOf(r);
    if (e.engine == "sumo") claim_.emplace("accattack.Simulation('" + r.experiment + "')");
    engine_ = MakeEngine(exp_, e);
    session_ = std::make_unique<RunSession>(exp_, o, *engine_);
    session_->Start();
    obs_ = session_->Observations();
  }
  ~Simulation() {
    try {
      Finish();
    } catch (...) {
    }
  }

  // Advances one step; returns the ACC vehicles' observations at the new step, or None once
  // the run has ended.
  py::object Step() {
    Stopped();
    if (!session_ || session_->done()) return py::none();
    const bool more = Guard([&] { return session_->Step(); });
    obs_ = more ? session_->Observations() : std::vector<StepObservation>{};
    return more ? Observations() : py::object(py::none());
  }

  py::object Current() {
    return !session_ || session_->done() ? py::object(py::none()) : Observations();
  }

  void SetAttack(const std::string& vehicle, double ds, double ddv) {
    Stopped();
    if (!session_ || session_->done()) throw InvalidInput("set_attack: the simulation has ended");
    bool known = false;
    for (const auto& o : obs_) known = known || o.vehicle == vehicle;
    if (!known) {
      throw InvalidInput("set_attack: '" + vehicle + "' is not an ACC vehicle on the road at t = " +
                         FormatNumber(session_->time()) + " s");
    }
    session_->Falsify(vehicle, {ds, ddv});  // for the next step
  }

  // Runs the remaining steps without falsification and returns summary.json (as text).
  std::string Finish() {
    Stopped();
    if (!session_) return summary_;
    obs_.clear();
    Guard([&] {
      session_->AdvanceTo(session_->end());
      summary_ = DumpJson(session_->Finish());
      return true;
    });
    End();
    return summary_;
  }

 private:
  // The session's error is the simulation's: the first time as it was thrown, afterwards
  // (step() or close() again) as a SimulationError that says the simulation had stopped, and
  // why. The run is over either way: libsumo is released, Ctrl-C is the interpreter's again.
  template <class F>
  bool Guard(F&& f) {
    try {
      return f();
    } catch (const std::exception& e) {
      stopped_ = e.what();
      End();
      throw;
    }
  }
  void Stopped() const {
    if (stopped_) throw SimulationError("the simulation had already stopped: " + *stopped_);
  }
  void End() {
    session_.reset();
    engine_.reset();
    claim_.reset();  // libsumo is closed: another run may use it
    signals_.Restore();
  }
  py::object Observations() {
    py::list out;
    const double t = session_->time();
    for (const auto& o : obs_) {
      py::dict d;
      d["vehicle"] = o.vehicle;
      d["t"] = t;
      d["has_leader"] = o.truth.has_leader;
      d["s"] = o.truth.has_leader ? py::object(py::float_(o.truth.s)) : py::object(py::none());
      d["dv"] = o.truth.has_leader ? py::object(py::float_(o.truth.dv)) : py::object(py::none());
      d["v"] = o.truth.v;
      const bool p = o.has_last && o.last_perceived.has_leader;
      d["perceived_s"] = p ? py::object(py::float_(o.last_perceived.s)) : py::object(py::none());
      d["perceived_dv"] = p ? py::object(py::float_(o.last_perceived.dv)) : py::object(py::none());
      out.append(d);
    }
    return out;
  }

  SignalGuard signals_;  // the interpreter's handlers, put back when the run is over
  Experiment exp_;
  std::optional<EmbeddedSumoClaim> claim_;
  std::unique_ptr<Engine> engine_;
  std::unique_ptr<RunSession> session_;
  std::vector<StepObservation> obs_;
  std::string summary_;
  std::optional<std::string> stopped_;
};

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "acc-attack's C++ core (use the accattack package, not this module)";
  static py::exception<InvalidInput> invalid(m, "InvalidInput", PyExc_ValueError);
  static py::exception<SimulationError> simulation(m, "SimulationError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      invalid(e.what());
    } catch (const SimulationError& e) {
      simulation(e.what());
    } catch (const Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
  m.attr("version") = ACC_ATTACK_VERSION;

  m.def("run", [](const std::string& experiment, py::object attacks, const std::string& engine,
                  std::optional<double> end, const std::string& out, py::dict options) {
    RunRequest r{experiment, std::move(attacks), engine, end, out, std::move(options)};
    return Run(r);
  });
  m.def("check", [](py::object attacks, std::optional<std::string> experiment) {
    AttackSet set;
    std::optional<Experiment> exp;
    if (experiment) exp = LoadExperiment(*experiment);
    if (py::isinstance<py::list>(attacks)) {
      set = AttacksFrom(attacks.cast<py::list>());
      if (exp) ReplaceAttacks(*exp, AttacksFrom(attacks.cast<py::list>()));
    } else {
      set = LoadAttacks(py::str(attacks).cast<std::string>(), {});
    }
    CheckOptions opt;
    return DumpJson(CheckReportToJson(CheckAttacks(set, exp ? &*exp : nullptr, opt)));
  });
  m.def("sweep", [](const std::string& study_file, const std::string& out, int jobs, bool resume, bool force) {
    const Study study = LoadStudy(study_file);
    const EngineArgs e = EngineArgsOf(study.engine);
    ValidateEngineArgs(e);
    SweepOptions opt;
    opt.out_dir = out;
    opt.jobs = jobs;
    opt.resume = resume;
    opt.force = force;
    opt.progress = false;
    opt.command_line = "python: accattack.sweep(" + study_file + ")";
    SignalGuard guard;
    const SweepReport rep = RunSweep(study, opt, [&e](const Experiment& exp, const RunOptions& ro) {
      return RunExperiment(exp, e, ro);
    });
    return (opt.out_dir / "results.csv").string();
  });
  py::class_<Simulation>(m, "Simulation")
      .def(py::init([](const std::string& experiment, py::object attacks, const std::string& engine,
                       std::optional<double> end, const std::string& out, py::dict options) {
        RunRequest r{experiment, std::move(attacks), engine, end, out, std::move(options)};
        return std::make_unique<Simulation>(std::move(r));
      }))
      .def("step", &Simulation::Step)
      .def("current", &Simulation::Current)
      .def("set_attack", &Simulation::SetAttack)
      .def("finish", &Simulation::Finish);
}
