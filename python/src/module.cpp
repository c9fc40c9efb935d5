// accattack._core: the Python API's bridge to the C++ library (pybind11). The Python layer
// (accattack/__init__.py) turns its results into dicts and pandas DataFrames.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "analysis/check.h"
#include "cli/engine_options.h"
#include "engine/run.h"
#include "io/attack_loader.h"
#include "io/experiment.h"
#include "io/xml_file.h"
#include "study/study.h"
#include "study/sweep.h"
#include "util/error.h"
#include "util/json_text.h"
#include "util/interrupt.h"

namespace py = pybind11;
using namespace accattack;

namespace {

// The run installs its own SIGINT/SIGTERM handlers (a Ctrl-C stops it within one step); the
// interpreter's are put back afterwards, so Ctrl-C raises KeyboardInterrupt again.
class SignalGuard {
 public:
  SignalGuard() {
    sigaction(SIGINT, nullptr, &int_);
    sigaction(SIGTERM, nullptr, &term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &int_, nullptr);
    sigaction(SIGTERM, &term_, nullptr);
    ClearPendingSignal();
  }

 private:
  struct sigaction int_ {}, term_ {};
};

// A Python callable g(x) as an Expression; the GIL is taken for each call (the stepping
// interface evaluates it on the engine's thread).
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
        const py::object y = (*guarded)(x);
        try {
          return y.cast<double>();
        } catch (const py::cast_error&) {
          throw InvalidInput(text + "(" + variable + " = " + FormatNumber(x) + ") returned " +
                             py::repr(y).cast<std::string>() + ", expected a float");
        }
      },
      text, variable);
}

std::optional<Expression> Function(const py::dict& a, const char* key, const char* variable,
                                   const std::map<std::string, double>& constants) {
  if (!a.contains(key) || a[key].is_none()) return std::nullopt;
  const py::object f = a[key];
  if (py::isinstance<py::str>(f)) return Expression::Compile(f.cast<std::string>(), variable, constants);
  if (!PyCallable_Check(f.ptr())) {
    throw InvalidInput(std::string(key) + ": expected an expression string in " + variable +
                       " or a callable g(" + variable + "), got " + py::str(f.get_type()).cast<std::string>());
  }
  std::string name = py::hasattr(f, "__name__") ? py::str(f.attr("__name__")).cast<std::string>() : "callable";
  return FromCallable(f, name, variable);
}

double Number(const py::dict& a, const char* key, double fallback) {
  if (!a.contains(key) || a[key].is_none()) return fallback;
  return a[key].cast<double>();
}

// accattack.Attack objects (as dicts) into an AttackSet, checked as the attack file loader
// checks a file.
AttackSet AttacksFrom(const py::list& list) {
  AttackSet set;
  std::map<std::string, std::string> attacked;  // vehicle -> attack id
  for (size_t i = 0; i < list.size(); ++i) {
    const py::dict a = list[i].cast<py::dict>();
    const std::string id = a.contains("id") ? a["id"].cast<std::string>() : "";
    const std::string where = "accattack.Attack #" + std::to_string(i) + " '" + id + "'";
    try {
      if (id.empty()) throw InvalidInput("id: expected a non-empty name");
      for (const auto& other : set.attacks) {
        if (other->id() == id) throw InvalidInput("duplicate attack id '" + id + "'");
      }
      const std::string type_name = a.contains("type") ? a["type"].cast<std::string>() : "additive";
      AttackType type;
      if (type_name == "additive") {
        type = AttackType::kAdditive;
      } else if (type_name == "multiplicative") {
        type = AttackType::kMultiplicative;
      } else {
        throw InvalidInput("type=\"" + type_name + "\", expected additive or multiplicative");
      }
      auto g1 = Function(a, "spacing", "s", {});
      auto g2 = Function(a, "relative_speed", "dv", {});
      if (!g1 && !g2) throw InvalidInput("falsifies nothing: give spacing= and/or relative_speed=");
      TimeWindow w{Number(a, "begin", 0.0), Number(a, "end", INFINITY)};
      std::vector<std::string> vehicles;
      if (a.contains("vehicles") && !a["vehicles"].is_none()) {
        const py::object v = a["vehicles"];
        if (py::isinstance<py::str>(v)) {
          vehicles = SplitIds(v.cast<std::string>());
        } else {
          vehicles = v.cast<std::vector<std::string>>();
        }
      }
      AttackTargets tg;
      if (a.contains("vtype") && !a["vtype"].is_none()) tg.vtype = a["vtype"].cast<std::string>();
      tg.share = Number(a, "share", -1.0);
      tg.count = a.contains("count") && !a["count"].is_none() ? a["count"].cast<long>() : -1;
      tg.seed = a.contains("seed") && !a["seed"].is_none() ? a["seed"].cast<long>() : 0;
      const int selectors = !vehicles.empty() + !tg.vtype.empty() + (tg.share >= 0.0) + (tg.count >= 0);
      if (selectors != 1) {
        throw InvalidInput("needs exactly one of vehicles=, vtype=, share=, count= (has " +
                           std::to_string(selectors) + ")");
      }
      if (tg.share >= 0.0 && tg.share > 1.0) throw InvalidInput("share=" + FormatNumber(tg.share) + ", expected [0, 1]");
      AttackSchedule sched;
      sched.period = Number(a, "period", 0.0);
      sched.duty = Number(a, "duty", 1.0);
      sched.mean_on = Number(a, "mean_on", 0.0);
      sched.mean_off = Number(a, "mean_off", 0.0);
      sched.seed = tg.seed;
      if (!(std::isfinite(w.begin))) throw InvalidInput("begin=" + FormatNumber(w.begin) + ", expected a finite time");
      if (sched.kind() == AttackSchedule::Kind::kFixed || sched.kind() == AttackSchedule::Kind::kPeriodic) {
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
  if (!r.attacks.is_none() && !list) file = py::str(r.attacks).cast<std::string>();
  Experiment exp = LoadExperiment(r.experiment, file);
  if (list) ReplaceAttacks(exp, AttacksFrom(r.attacks.cast<py::list>()));
  const auto opt = [&](const char* k) { return r.options.contains(k) ? r.options[k] : py::none(); };
  if (!opt("seed").is_none()) exp.seed = opt("seed").cast<long>();
  if (!opt("noise_seed").is_none()) exp.noise.seed = opt("noise_seed").cast<long>();
  return exp;
}

std::pair<cli::EngineArgs, RunOptions> OptionsOf(const RunRequest& r) {
  cli::EngineArgs e;
  e.engine = r.engine;
  RunOptions o;
  o.out_dir = r.out;
  o.end_override = r.end;
  o.command_line = "python: accattack.run(" + r.experiment + ")";
  for (const auto& [k, v] : r.options) {
    const std::string key = py::str(k).cast<std::string>();
    if (key == "seed" || key == "noise_seed") continue;
    if (key == "integrator") {
      e.integrator = v.cast<std::string>();
    } else if (key == "dt") {
      e.dt = v.cast<double>();
    } else if (key == "rtol") {
      e.rtol = v.cast<double>();
    } else if (key == "read") {
      e.read = v.cast<std::string>();
    } else if (key == "sumo_warnings") {
      e.sumo_warnings = v.cast<bool>();
    } else if (key == "trajectories") {
      o.trajectories = ParseTrajectoryFilter(v.cast<std::string>());
    } else if (key == "trajectory_period") {
      o.trajectory_period = v.cast<double>();
    } else {
      throw InvalidInput("unknown option " + key + "= (expected seed, noise_seed, integrator, dt, rtol, read, "
                         "sumo_warnings, trajectories, trajectory_period)");
    }
  }
  if (e.engine != "sumo" && e.engine != "traci" && e.engine != "ode") {
    throw InvalidInput("engine=\"" + e.engine + "\", expected sumo, traci or ode");
  }
  cli::ValidateEngineArgs(e);
  return {e, o};
}

std::string Run(const RunRequest& r) {
  Experiment exp = ExperimentOf(r);
  auto [e, o] = OptionsOf(r);
  SignalGuard guard;
  return DumpJson(cli::RunWithEngine(exp, e, o));
}

// The stepping interface: the run goes on in a thread of its own; step() lets it advance one
// step and waits for the next one (the GIL is released meanwhile).
class Simulation {
 public:
  explicit Simulation(RunRequest r) : exp_(ExperimentOf(r)) {
    auto [e, o] = OptionsOf(r);
    if (e.engine != "sumo") throw InvalidInput("Simulation: engine=\"" + e.engine + "\": stepping is on engine=\"sumo\" only");
    opt_ = o;
    args_ = e;
    opt_.step_hook = [this](double t, const std::vector<StepObservation>& obs,
                            std::map<std::string, NoiseDraw>& falsify) { Hook(t, obs, falsify); };
    thread_ = std::thread([this] {
      try {
        summary_ = DumpJson(cli::RunWithEngine(exp_, args_, opt_));
      } catch (...) {
        error_ = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(m_);
      finished_ = true;
      at_hook_ = false;
      cv_.notify_all();
    });
    WaitForEngine();
    Rethrow();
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
    if (finished_) return py::none();
    {
      std::lock_guard<std::mutex> lock(m_);
      go_ = true;
      at_hook_ = false;
      cv_.notify_all();
    }
    WaitForEngine();
    Rethrow();
    return Observations();
  }

  py::object Current() { return finished_ ? py::object(py::none()) : Observations(); }

  void SetAttack(const std::string& vehicle, double ds, double ddv) {
    if (finished_) throw InvalidInput("set_attack: the simulation has ended");
    bool known = false;
    for (const auto& o : obs_) known = known || o.vehicle == vehicle;
    if (!known) {
      throw InvalidInput("set_attack: '" + vehicle + "' is not an ACC vehicle on the road at t = " +
                         FormatNumber(t_) + " s");
    }
    pending_[vehicle] = {ds, ddv};
  }

  // Runs the remaining steps without falsification and returns summary.json (as text).
  std::string Finish() {
    if (!thread_.joinable()) {
      Rethrow();
      return summary_;
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      closing_ = true;
      go_ = true;
      cv_.notify_all();
    }
    {
      py::gil_scoped_release release;
      thread_.join();
    }
    Rethrow();
    return summary_;
  }

 private:
  void Hook(double t, const std::vector<StepObservation>& obs, std::map<std::string, NoiseDraw>& falsify) {
    std::unique_lock<std::mutex> lock(m_);
    if (closing_) return;
    t_ = t;
    obs_ = obs;
    at_hook_ = true;
    go_ = false;
    cv_.notify_all();
    cv_.wait(lock, [this] { return go_; });
    if (!closing_) falsify = pending_;
    pending_.clear();
  }
  void WaitForEngine() {
    py::gil_scoped_release release;
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [this] { return at_hook_ || finished_; });
  }
  void Rethrow() {
    if (error_) {
      auto e = error_;
      error_ = nullptr;
      if (thread_.joinable()) {
        py::gil_scoped_release release;
        thread_.join();
      }
      std::rethrow_exception(e);
    }
  }
  py::object Observations() {
    py::list out;
    for (const auto& o : obs_) {
      py::dict d;
      d["vehicle"] = o.vehicle;
      d["t"] = t_;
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

  SignalGuard signals_;  // the interpreter's handlers, put back when the simulation is gone
  Experiment exp_;
  cli::EngineArgs args_;
  RunOptions opt_;
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool at_hook_ = false, go_ = false, finished_ = false, closing_ = false;
  double t_ = 0.0;
  std::vector<StepObservation> obs_;
  std::map<std::string, NoiseDraw> pending_;
  std::string summary_;
  std::exception_ptr error_;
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
  m.def("sweep", [](const std::string& study_file, const std::string& out, int jobs, bool resume) {
    const Study study = LoadStudy(study_file);
    const cli::EngineArgs e = cli::EngineArgsOf(study.engine);
    cli::ValidateEngineArgs(e);
    SweepOptions opt;
    opt.out_dir = out;
    opt.jobs = jobs;
    opt.resume = resume;
    opt.progress = false;
    opt.command_line = "python: accattack.sweep(" + study_file + ")";
    SignalGuard guard;
    const SweepReport rep = RunSweep(study, opt, [&e](const Experiment& exp, const RunOptions& ro) {
      return cli::RunWithEngine(exp, e, ro);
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
