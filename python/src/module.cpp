// accattack._core: the Python API's bridge to the C++ library (pybind11). The Python layer
// (accattack/__init__.py) turns its results into dicts and pandas DataFrames.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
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

// A Python callable g(x) of attack `attack` as an Expression; the GIL is taken for each call
// (the stepping interface evaluates it on the engine's thread). A Ctrl-C during a call stops
// the run at the step of that call. A value that is no finite float is an error naming the
// attack, the callable and its argument (the run adds the time): an attack file's expression
// that is nowhere finite is refused at load, a callable can only be judged when called.
Expression FromCallable(const py::object& f, const std::string& name, const std::string& variable,
                        const std::string& attack) {
  // Released with the GIL held, whichever thread drops the last reference.
  std::shared_ptr<py::object> guarded(new py::object(f), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
  std::string text = "python:" + name;
  return Expression::FromFunction(
      [guarded, text, variable, attack](double x) {
        py::gil_scoped_acquire gil;
        const std::string call = "attack '" + attack + "': " + text + "(" + variable + " = " + FormatNumber(x) + ")";
        py::object y;
        try {
          y = (*guarded)(x);
        } catch (py::error_already_set& e) {
          if (e.matches(PyExc_KeyboardInterrupt)) StopForKeyboardInterrupt();
          // Wherever it is called (the attack, the run's stealth measurement, check): the same
          // error, with the exception's type, message and traceback.
          throw SimulationError(call + " raised " + e.what());
        }
        CheckPythonSignals();
        double value = 0.0;
        try {
          value = y.cast<double>();
        } catch (const py::cast_error&) {
          throw InvalidInput(call + " returned " + py::repr(y).cast<std::string>() + ", expected a float");
        }
        if (!std::isfinite(value)) {  // as a raising callable: the run adds the time
          throw SimulationError(call + " returned " + py::repr(y).cast<std::string>() +
                                ", expected a finite float");
        }
        return value;
      },
      text, variable);
}

// The <attack> attribute each accattack.Attack keyword stands for, and the kind of value it
// takes (docs/python.md): the attack is then built by the attack file's own loader.
enum class Kind { kText, kFunction, kKnots, kNumber, kInteger, kIds, kNumberOrPair };
struct Keyword {
  const char* python;
  const char* xml;
  Kind kind;
};
constexpr Keyword kKeywords[] = {
    {"id", "id", Kind::kText},
    {"type", "type", Kind::kText},
    {"spacing", "spacing", Kind::kFunction},
    {"relative_speed", "relativeSpeed", Kind::kFunction},
    {"spacing_table", "spacingTable", Kind::kKnots},
    {"relative_speed_table", "relativeSpeedTable", Kind::kKnots},
    {"leader_speed", "leaderSpeed", Kind::kFunction},
    {"leader_accel", "leaderAccel", Kind::kFunction},
    {"ramp_in", "rampIn", Kind::kNumber},
    {"ramp_out", "rampOut", Kind::kNumber},
    {"ramp_shape", "rampShape", Kind::kText},
    {"weight", "weight", Kind::kKnots},
    {"vehicles", "vehicles", Kind::kIds},
    {"vtype", "vType", Kind::kText},
    {"share", "share", Kind::kNumber},
    {"count", "count", Kind::kInteger},
    {"seed", "seed", Kind::kInteger},
    {"begin", "begin", Kind::kNumber},
    {"end", "end", Kind::kNumber},
    {"period", "period", Kind::kNumber},
    {"duty", "duty", Kind::kNumber},
    {"mean_on", "meanOn", Kind::kNumber},
    {"mean_off", "meanOff", Kind::kNumber},
    {"trigger_edge", "triggerEdge", Kind::kText},
    {"trigger_spacing_below", "triggerSpacingBelow", Kind::kNumber},
    {"trigger_speed_below", "triggerSpeedBelow", Kind::kNumber},
    {"duration", "duration", Kind::kNumber},
    {"message", "message", Kind::kText},
    {"message_delay", "messageDelay", Kind::kNumber},
    {"message_delay_rate", "messageDelayRate", Kind::kNumber},
    {"message_loss", "messageLoss", Kind::kNumber},
    {"message_from", "messageFrom", Kind::kText},
    {"message_value", "messageValue", Kind::kNumberOrPair},
    {"message_range", "messageRange", Kind::kNumberOrPair},
    {"ghost_gap", "ghostGap", Kind::kNumber},
    {"ghost_decel", "ghostDecel", Kind::kNumber},
    {"ghost_mode", "ghostMode", Kind::kText},
};

// The name the loader's messages give the Python attacks ("<name>:<line>: <attack> ...").
constexpr const char* kAttackText = "accattack.Attack objects";

std::string TypeName(const py::handle& value) {
  return py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
}

// A number (int or float, not bool) as exact text.
std::string NumberText(const py::handle& value, const std::string& key) {
  // numbers.Real: int, float and numpy's numbers; bool is an int to Python, not here.
  const bool number = py::isinstance(value, py::module_::import("numbers").attr("Real")) &&
                      !py::isinstance<py::bool_>(value);
  if (!number) {
    throw InvalidInput(key + "=" + py::repr(value).cast<std::string>() +
                       ": expected a number (int or float), got " + TypeName(value));
  }
  const double x = PyFloat_AsDouble(value.ptr());
  if (PyErr_Occurred() != nullptr) {  // an int beyond a double
    PyErr_Clear();
    throw InvalidInput(key + "=" + py::repr(value).cast<std::string>() + ": too large for a float");
  }
  if (!std::isfinite(x)) {
    throw InvalidInput(key + "=" + py::repr(value).cast<std::string>() + ": expected a finite number");
  }
  return FormatNumber(x);  // the shortest text that reads back as x
}

std::string IntegerText(const py::handle& value, const std::string& key) {
  const bool integer = py::isinstance(value, py::module_::import("numbers").attr("Integral")) &&
                       !py::isinstance<py::bool_>(value);
  if (!integer) {
    throw InvalidInput(key + "=" + py::repr(value).cast<std::string>() + ": expected an int, got " +
                       TypeName(value));
  }
  PyObject* index = PyNumber_Index(value.ptr());  // numpy's integers as a Python int
  if (index == nullptr) {
    PyErr_Clear();
    throw InvalidInput(key + "=" + py::repr(value).cast<std::string>() + ": expected an int");
  }
  return py::str(py::reinterpret_steal<py::object>(index)).cast<std::string>();
}

// Knots as "x0:y0 x1:y1" or a sequence of (x, y) pairs of numbers.
std::string KnotsText(const py::handle& value, const std::string& key) {
  if (py::isinstance<py::str>(value)) return Text(value, key);
  if (!py::isinstance<py::sequence>(value)) {
    throw InvalidInput(key + ": expected \"x0:y0 x1:y1 ...\" or a sequence of (x, y) pairs, got " +
                       TypeName(value));
  }
  std::string out;
  for (const auto& item : value.cast<py::sequence>()) {
    if (!py::isinstance<py::sequence>(item) || py::isinstance<py::str>(item) || py::len(item) != 2) {
      throw InvalidInput(key + ": " + py::repr(item).cast<std::string>() + " is not an (x, y) pair");
    }
    const py::sequence pair = item.cast<py::sequence>();
    const py::object x = pair[0], y = pair[1];
    out += (out.empty() ? "" : " ") + NumberText(x, key) + ":" + NumberText(y, key);
  }
  return out;
}

// messageValue= / messageRange=: a number (a speed's), an (x, y) pair or "x,y" (a position's).
std::string NumberOrPairText(const py::handle& value, const std::string& key) {
  if (py::isinstance<py::str>(value)) return Text(value, key);
  if (!py::isinstance<py::sequence>(value)) return NumberText(value, key);
  const py::sequence pair = value.cast<py::sequence>();
  if (py::len(pair) != 2) {
    throw InvalidInput(key + ": " + py::repr(value).cast<std::string>() + " is not an (x, y) pair");
  }
  return NumberText(pair[0], key) + "," + NumberText(pair[1], key);
}

// vehicles= as "v1 v2" or a sequence of ids (each a str without blanks).
std::string IdsText(const py::handle& value, const std::string& key) {
  if (py::isinstance<py::str>(value)) return Text(value, key);
  if (!py::isinstance<py::sequence>(value)) {
    throw InvalidInput(key + ": expected ids as \"v1 v2\" or a sequence of str, got " + TypeName(value));
  }
  std::string out;
  for (const auto& item : value.cast<py::sequence>()) {
    const std::string id = Text(item, key);
    if (id.empty() || id.find_first_of(" \t\r\n") != std::string::npos) {
      throw InvalidInput(key + ": " + py::repr(item).cast<std::string>() + " is not a vehicle id "
                         "(non-empty, no blanks)");
    }
    out += (out.empty() ? "" : " ") + id;
  }
  return out;
}

// An attribute value as XML text ("&<>\"'" and the blanks pugixml would fold, escaped).
std::string Escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\t': out += "&#9;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      default: out += c;
    }
  }
  return out;
}

// One accattack.Attack (as a dict) as an <attack> line; its callables go to `code`.
std::string AttackLine(const py::dict& a, const std::string& id, std::map<std::string, Expression>& code) {
  for (const auto& item : a) {
    const std::string key = Text(py::str(item.first), "keyword");
    const bool known = std::any_of(std::begin(kKeywords), std::end(kKeywords),
                                   [&](const Keyword& w) { return key == w.python; });
    if (!known) throw InvalidInput("unknown keyword " + key + "=");
  }
  std::string line = "<attack";
  for (const Keyword& w : kKeywords) {
    if (!a.contains(w.python) || a[w.python].is_none()) continue;
    const py::object v = a[w.python];
    std::string text;
    switch (w.kind) {
      case Kind::kText: text = Text(v, w.python); break;
      case Kind::kNumber: text = NumberText(v, w.python); break;
      case Kind::kInteger: text = IntegerText(v, w.python); break;
      case Kind::kKnots: text = KnotsText(v, w.python); break;
      case Kind::kIds: text = IdsText(v, w.python); break;
      case Kind::kNumberOrPair: text = NumberOrPairText(v, w.python); break;
      case Kind::kFunction:
        if (py::isinstance<py::str>(v)) {
          text = Text(v, w.python);
        } else if (PyCallable_Check(v.ptr())) {
          const std::string name =
              py::hasattr(v, "__name__") ? Text(py::str(v.attr("__name__")), "__name__") : "callable";
          const std::string var = std::string(w.python) == "spacing"          ? "s"
                                  : std::string(w.python) == "relative_speed" ? "dv"
                                  : std::string(w.python) == "leader_speed"   ? "vl"
                                                                              : "al";
          text = "python:" + name;
          code.emplace(w.xml, FromCallable(v, name, var, id));
        } else {
          throw InvalidInput(std::string(w.python) + ": expected an expression string or a callable, got " +
                             TypeName(v));
        }
        break;
    }
    line += std::string(" ") + w.xml + "=\"" + Escaped(text) + "\"";
  }
  return line + "/>\n";
}

// The loader's "accattack.Attack objects:<line>: <attack> " as "accattack.Attack #i 'id': ".
std::string Located(std::string message, const std::vector<std::string>& where) {
  const std::string name = kAttackText;
  for (size_t at = message.find(name + ":"); at != std::string::npos; at = message.find(name + ":", at + 1)) {
    size_t end = at + name.size() + 1;
    size_t line = 0;
    while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end]))) {
      line = line * 10 + static_cast<size_t>(message[end++] - '0');
    }
    if (line < 2 || line - 2 >= where.size()) continue;
    const std::string tag = ": <attack> ";
    const bool tagged = message.compare(end, tag.size(), tag) == 0;
    message.replace(at, end - at + (tagged ? tag.size() : 0), where[line - 2] + (tagged ? ": " : ""));
  }
  return message;
}

// accattack.Attack objects (as dicts) into an AttackSet, built by the attack file's loader
// (one <attack> line each).
AttackSet AttacksFrom(const py::list& list) {
  std::string text = "<attacks>\n";
  std::vector<std::map<std::string, Expression>> code(list.size());
  std::vector<std::string> where;
  for (size_t i = 0; i < list.size(); ++i) {
    const py::dict a = list[i].cast<py::dict>();
    std::string id;
    try {
      id = a.contains("id") ? Text(a["id"], "id") : "";
    } catch (const InvalidInput& e) {
      throw InvalidInput("accattack.Attack #" + std::to_string(i) + ": " + e.what());
    }
    where.push_back("accattack.Attack #" + std::to_string(i) + " '" + id + "'");
    try {
      text += AttackLine(a, id, code[i]);
    } catch (const InvalidInput& e) {
      throw InvalidInput(where.back() + ": " + e.what());
    }
  }
  text += "</attacks>\n";
  AttackSet set;
  try {
    set = LoadAttacksFromText(kAttackText, std::move(text), std::move(code));
  } catch (const InvalidInput& e) {
    throw InvalidInput(Located(e.what(), where));
  }
  set.file = "(accattack.Attack objects)";
  set.where = where;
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
    e.integrator = ParseIntegrator(Text(v, "integrator"));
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
  e.engine = ParseEngineKind(r.engine, "engine=\"" + r.engine + "\", ");
  return {e, o};  // the engine arguments are checked once, by MakeEngine
}

std::string Run(const RunRequest& r) {
  Experiment exp = ExperimentOf(r);
  auto [e, o] = OptionsOf(r);
  std::optional<EmbeddedSumoClaim> claim;
  if (e.engine == EngineKind::kSumo) claim.emplace("accattack.run('" + r.experiment + "')");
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
    if (e.engine == EngineKind::kSumo) claim_.emplace("accattack.Simulation('" + r.experiment + "')");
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
