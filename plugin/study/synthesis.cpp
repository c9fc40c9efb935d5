#include "study/synthesis.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "analysis/stealth_set.h"
#include "check/check.h"
#include "io/attack_loader.h"
#include "io/out_dir.h"
#include "io/run_dir.h"
#include "io/xml_file.h"
#include "session/run.h"
#include "study/input_fingerprint.h"
#include "study/optimizer.h"
#include "study/sweep.h"
#include "study/worker_pool.h"
#include "util/csv.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/json_text.h"

namespace accattack {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kDescriptionFile = "synthesis.txt";
constexpr const char* kInputsFile = "synthesis-inputs.txt";

std::string ReadTextFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string FirstLine(const std::string& text) {
  std::string s = text.substr(0, text.find('\n'));
  if (s.size() > 2000) s = s.substr(0, 2000) + "...";
  return s;
}

// Everything the searches and the final phase share.
struct Context {
  const Study* study = nullptr;
  const SynthesisSpec* spec = nullptr;
  const SynthesisRunFunction* run = nullptr;
  std::vector<size_t> searched;  // indices into study->parameters
  std::vector<double> lo, hi;
  StudyPoint fixed;
  EngineArgs search_engine;  // ODE (euler with noise)
  EngineArgs confirm_engine;  // confirm="sumo": embedded SUMO, or TraCI with <engine name="traci">
  fs::path attack_template;
  // Every file the searches read (study, experiment, attack template, SUMO config, net, routes,
  // additional files): their contents are fingerprinted for --resume.
  std::vector<fs::path> inputs;
  StealthCheckOptions search_check;
  StealthCheckOptions final_check;
};

StealthCheckOptions CheckOptionsOf(const AttackSet& attacks) {
  StealthCheckOptions c;
  if (attacks.domain.s_min) c.domain.s_min = *attacks.domain.s_min;
  if (attacks.domain.s_max) c.domain.s_max = *attacks.domain.s_max;
  if (attacks.domain.dv_min) c.domain.dv_min = *attacks.domain.dv_min;
  if (attacks.domain.dv_max) c.domain.dv_max = *attacks.domain.dv_max;
  return c;
}

// The study point of x at a <mitigationActions> index (nullopt: the <mitigation> as written).
StudyPoint PointOf(const Context& ctx, const std::vector<double>& x,
                   const std::optional<size_t>& action = std::nullopt) {
  StudyPoint p = ctx.fixed;
  p.mitigation_action = action;
  for (const auto& q : ctx.study->parameters) p.parameters.push_back(q.values.front());
  for (size_t k = 0; k < ctx.searched.size(); ++k) p.parameters[ctx.searched[k]] = x[k];
  return p;
}

std::map<std::string, double> ConstantsAt(const Context& ctx, const std::vector<double>& x) {
  return ConstantsOf(*ctx.study, PointOf(ctx, x).parameters);
}

// Every attack of the experiment in its stealth set at every profile time; the violation is
// how far the witnesses lie beyond their bounds (1 for an undefined or uncertified function).
bool InSet(const Experiment& exp, const StealthCheckOptions& base, double& violation,
           std::string& verdict) {
  violation = 0.0;
  bool all = true;
  StealthCheckOptions opt = CheckOptionsOf(exp.attacks);
  opt.samples = base.samples;
  opt.profile_samples = base.profile_samples;
  for (const auto& a : exp.attacks.attacks) {
    const StealthSetCheck c = CheckStealthSet(*a, opt);
    if (c.in_set) continue;
    all = false;
    verdict += (verdict.empty() ? "" : "; ") + a->id() + ": " + c.verdict;
    for (const auto& v : c.violations) {
      const double d = std::abs(v.quantity - v.bound);
      violation += std::isfinite(d) ? d : 1.0;
    }
  }
  if (!all && !(violation > 0.0)) violation = 1e-9;
  return all;
}

double Number(const Json& j, const std::string& key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}

// The attacked vehicles' smallest measured fraction of attacked samples in the set.
double FractionInSet(const Json& summary) {
  double f = kNaN;
  if (!summary.contains("stealth") || !summary["stealth"].is_object()) return f;
  for (const auto& [id, s] : summary["stealth"].items()) {
    const double x = s.contains("fraction_in_set") && s["fraction_in_set"].is_number()
                         ? s["fraction_in_set"].get<double>()
                         : kNaN;
    if (std::isfinite(x) && !(x >= f)) f = x;
  }
  return f;
}

// "on noise seed 3", or "on the run" without training seeds (the experiment has no <noise>).
std::string RunName(bool noise, long seed) { return noise ? "on noise seed " + std::to_string(seed) : "on the run"; }

// Why the objective's key is not a number in a summary: "network.mean_time_loss_s is null on
// noise seed 1 (network.vehicles_arrived = 0: no vehicle arrived by the run's end)".
std::string UndefinedObjective(const Json& summary, const std::string& key, const std::string& run) {
  std::string why = key + " is null " + run;
  if (key.rfind("network.", 0) == 0 && summary.contains("network") && summary["network"].contains("vehicles_arrived")) {
    const Json& n = summary["network"]["vehicles_arrived"];
    const long arrived = n.is_number() ? n.get<long>() : -1;
    why += " (network.vehicles_arrived = " + std::to_string(arrived) +
           (arrived == 0 ? ": no vehicle arrived by the run's end)" : ")");
  }
  return why;
}

// Runs `exp` once per seed (the detectors at `thresholds`) and folds the summaries.
SeedSetResult RunSeeds(const Context& ctx, Experiment& exp, const std::vector<long>& seeds,
                       const EngineArgs& engine, const std::string& phase,
                       const std::map<std::string, double>& thresholds) {
  SeedSetResult r;
  r.seeds = seeds;
  for (auto& d : exp.detectors) {
    if (const auto it = thresholds.find(d.id); it != thresholds.end()) d.threshold = it->second;
  }
  std::vector<long> list = seeds;
  if (list.empty()) list.push_back(exp.noise.seed);  // without noise: one deterministic run
  const std::string key = ctx.spec->ObjectiveKey();
  double sum = 0.0, asv = 0.0, fuel = 0.0;
  for (long seed : list) {
    exp.noise.seed = seed;
    Json summary;
    try {
      summary = (*ctx.run)(exp, engine, phase);
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      r.error = "noise seed " + std::to_string(seed) + ": " + FirstLine(e.what());
      return r;
    }
    const Json m = MetricsOfSummary(summary);
    const double value = ObjectiveOfRun(*ctx.spec, summary, m);
    if (!std::isfinite(value) && r.undefined.empty()) r.undefined = UndefinedObjective(summary, key, RunName(!seeds.empty(), seed));
    sum += value;
    r.safety.Add(summary, ctx.spec->ttc_cap);
    asv += Number(m, "asv_mps");
    fuel += Number(m, "fuel_mean_l");
    const double a = Number(m, "asv_mps");
    if (!(a >= r.asv_min)) r.asv_min = a;
    r.collisions += m["collisions"].is_number() ? m["collisions"].get<long>() : 0;
    const double f = FractionInSet(summary);
    if (std::isfinite(f) && !(f >= r.fraction_in_set_min)) r.fraction_in_set_min = f;
    if (summary.contains("detection")) {
      for (const auto& [id, d] : summary["detection"].items()) {
        const double st = d.contains("max_statistic_attacked") && d["max_statistic_attacked"].is_number()
                              ? d["max_statistic_attacked"].get<double>()
                              : 0.0;  // the attack never ran: it added nothing
        auto [it, fresh] = r.max_statistic.emplace(id, st);
        if (!fresh) it->second = std::max(it->second, st);
        r.alarms[id] += d.value("alarms", 0L);
      }
    }
  }
  const double n = static_cast<double>(list.size());
  r.objective = sum / n;
  r.asv_mps = asv / n;
  r.fuel_mean_l = fuel / n;
  return r;
}

// RunSeeds, and for brakeCollision twice: up to the brake (the constraints: detectors, collisions)
// and with the probe (the damage: objective, safety measures, ASV, and brake_collisions).
SeedSetResult RunSeedsFor(const Context& ctx, Experiment& exp, const std::vector<long>& seeds,
                          const EngineArgs& engine, const std::string& phase,
                          const std::map<std::string, double>& thresholds) {
  if (!ctx.spec->UnderBrake()) return RunSeeds(ctx, exp, seeds, engine, phase, thresholds);
  SeedSetResult before;
  {
    const UntilBrake until(exp);
    before = RunSeeds(ctx, exp, seeds, engine, phase, thresholds);
  }
  SeedSetResult r = RunSeeds(ctx, exp, seeds, engine, phase, thresholds);
  if (r.error.empty()) r.error = before.error;
  r.brake_collisions = r.collisions;
  r.collisions = before.collisions;
  r.max_statistic = before.max_statistic;
  r.alarms = before.alarms;
  r.fraction_in_set_min = before.fraction_in_set_min;
  return r;
}

Experiment BaselineExperiment(const Context& ctx, const std::optional<size_t>& action = std::nullopt) {
  Experiment exp = BuildExperiment(*ctx.study, PointOf(ctx, ctx.lo, action));
  exp.attacks = AttackSet{};
  return exp;
}

// The objective must be a number on the attack-free run of every training seed (timeLoss needs
// an arrived vehicle): refused before any search, with <synthesize>'s file:line.
void RequireObjective(const Context& ctx, const Json& summary, const std::string& run) {
  const std::string key = ctx.spec->ObjectiveKey();
  if (std::isfinite(ObjectiveOfRun(*ctx.spec, summary, MetricsOfSummary(summary)))) return;
  throw InvalidInput(ctx.spec->where + ": objective=\"" + ctx.spec->objective + "\" is undefined on this scenario: " +
                     UndefinedObjective(summary, key, run) + " without an attack in " +
                     ctx.study->experiment.string() + "; choose an objective the scenario produces (asv, fuel)");
}

// Per detector: its statistic over the whole attack-free run (max_statistic), per seed. Checks
// the objective on each of these runs (on one deterministic run without training seeds).
std::map<std::string, std::vector<double>> BaselineStatistics(const Context& ctx, const std::optional<size_t>& action) {
  std::map<std::string, std::vector<double>> out;
  Experiment exp = BaselineExperiment(ctx, action);
  std::optional<UntilBrake> until;
  if (ctx.spec->UnderBrake()) until.emplace(exp);  // the statistics before the brake
  if (ctx.spec->training_seeds.empty()) RequireObjective(ctx, (*ctx.run)(exp, ctx.search_engine, "baseline"), RunName(false, 0));
  for (long seed : ctx.spec->training_seeds) {
    exp.noise.seed = seed;
    const Json s = (*ctx.run)(exp, ctx.search_engine, "baseline");
    RequireObjective(ctx, s, RunName(true, seed));
    if (!s.contains("detection")) continue;
    for (const auto& [id, d] : s["detection"].items()) {
      out[id].push_back(d.contains("max_statistic") && d["max_statistic"].is_number()
                            ? d["max_statistic"].get<double>()
                            : 0.0);
    }
  }
  return out;
}

// The thresholds and their false-alarm rates on the training baseline, for one target.
void ThresholdsOf(const Context& ctx, const std::map<std::string, std::vector<double>>& base,
                  TargetResult& t) {
  const Experiment exp = BaselineExperiment(ctx, t.action);
  for (const auto& id : t.target.evade) {
    double thr = 0.0;
    for (const auto& d : exp.detectors) {
      if (d.id == id) thr = d.threshold;
    }
    const auto it = base.find(id);
    std::vector<double> stats = it != base.end() ? it->second : std::vector<double>{};
    std::sort(stats.begin(), stats.end(), std::greater<double>());
    if (t.target.false_alarm_rate && !stats.empty()) {
      const size_t k = std::min(stats.size() - 1,
                                static_cast<size_t>(std::floor(*t.target.false_alarm_rate *
                                                               static_cast<double>(stats.size()) + 1e-9)));
      thr = stats[k];
    }
    long above = 0;
    for (double s : stats) above += s > thr;
    t.thresholds[id] = thr;
    t.false_alarm_rate[id] = stats.empty() ? kNaN : static_cast<double>(above) / static_cast<double>(stats.size());
  }
}

// One point of one target's search: the damage over the training seeds and the violation.
void EvaluatePoint(const Context& ctx, const TargetResult& t, Evaluation& e) {
  Experiment exp;
  try {
    exp = BuildExperiment(*ctx.study, PointOf(ctx, e.x, t.action));
  } catch (const std::exception& ex) {
    e.violation = 1.0;
    e.note = "cannot build the experiment: " + FirstLine(ex.what());
    return;
  }
  std::string verdict;
  const bool in_set = InSet(exp, ctx.search_check, e.violation, verdict);
  const SeedSetResult r = RunSeedsFor(ctx, exp, ctx.spec->training_seeds, ctx.search_engine, "search", t.thresholds);
  if (!r.error.empty()) {
    e.violation = std::max(e.violation, 1.0);
    e.note = "run failed: " + r.error;
    return;
  }
  e.value = ctx.spec->Maximise() ? r.objective : -r.objective;
  std::string why = in_set ? "" : "not in the set: " + verdict;
  if (!r.undefined.empty()) {
    e.violation = std::max(e.violation, 1.0);
    why += (why.empty() ? "" : "; ") + ("objective undefined: " + r.undefined);
  }
  if (r.collisions > 0) {
    e.violation += static_cast<double>(r.collisions);
    why += (why.empty() ? "" : "; ") + std::to_string(r.collisions) + " collision(s)";
  }
  for (const auto& [id, thr] : t.thresholds) {
    const double bound = thr * (1.0 - t.margin);
    const auto it = r.max_statistic.find(id);
    const double st = it == r.max_statistic.end() ? 0.0 : it->second;
    // A threshold of 0 (a falseAlarmRate threshold of a statistic that is 0 on the baseline):
    // the detector alarms at any statistic > 0, so the attack must leave it at 0.
    if (st < bound || (bound <= 0.0 && st <= 0.0)) continue;
    e.violation += (st - bound) / std::max(thr, 1e-9) + 1e-9;
    why += (why.empty() ? "" : "; ") + id + " statistic " + FormatNumber(st) + (bound <= 0.0 ? " > " : " >= ") +
           FormatNumber(bound);
  }
  e.feasible = why.empty() && std::isfinite(e.value);
  e.note = why;
}

// NLopt's options of one start (messages name <synthesize>'s attributes and file:line).
OptimizeOptions SearchOptions(const SynthesisSpec& spec, int start) {
  OptimizeOptions o;
  o.global = spec.global;
  o.local = spec.local;
  o.global_evaluations = spec.global_evaluations;
  o.local_evaluations = spec.local_evaluations;
  o.seed = static_cast<unsigned>(spec.seed + start);
  o.constrained_global = true;
  o.polish_infeasible = true;
  o.population = spec.population;
  o.where = spec.where;
  return o;
}

// One search (target, start): NLopt over the box; the record of what it found.
Json Search(const Context& ctx, const TargetResult& t, int start) {
  const OptimizeOptions o = SearchOptions(*ctx.spec, start);
  const ObjectiveFunction f = [&](Evaluation& e) { EvaluatePoint(ctx, t, e); };
  const OptimizeResult res = MaximizeFeasible(ctx.lo, ctx.hi, f, o);
  Json rec;
  rec["target"] = t.key;
  rec["start"] = start;
  rec["status"] = "ok";
  rec["found"] = res.found;
  rec["x"] = res.found ? Json(res.best.x) : Json(nullptr);
  rec["value"] = res.found ? Json(res.best.value) : Json(nullptr);
  rec["global_status"] = res.global_status;
  rec["local_status"] = res.local_status;
  Json path = Json::array();
  for (const auto& e : res.path) {
    path.push_back({{"phase", e.phase}, {"x", e.x}, {"feasible", e.feasible},
                    {"value", std::isfinite(e.value) ? Json(e.value) : Json(nullptr)},
                    {"violation", e.violation}, {"note", e.note}});
  }
  rec["path"] = path;
  return rec;
}

// --- Records, the searches as the worker pool's jobs ----------------------------------------

fs::path RecordsDir(const fs::path& out) { return out / "searches.d"; }
fs::path RecordPath(const fs::path& out, const std::string& target, int start) {
  return RecordsDir(out) / (target + "." + std::to_string(start) + ".json");
}

std::optional<Json> ReadRecord(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  Json j = Json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("target") || !j.contains("status")) {
    throw InvalidInput(p.string() + ": not a search record of acc-attack synthesize; remove it to redo the search");
  }
  return j;
}

// The searches as the worker pool's jobs: job j is start j % starts of target j / starts
// (target-major), recorded in out/searches.d/<target>.<start>.json.
PoolJobs SearchJobs(const Context& ctx, const std::vector<TargetResult>& targets, const SynthesisOptions& opt) {
  const long starts = ctx.spec->starts;
  const auto target = [&targets, starts](long j) -> const TargetResult& { return targets[static_cast<size_t>(j / starts)]; };
  const auto name = [target, starts](long j) { return target(j).key + "." + std::to_string(j % starts); };
  PoolJobs jobs;
  jobs.work = [&ctx, target, starts](long j) { return Search(ctx, target(j), static_cast<int>(j % starts)); };
  jobs.record = [&opt, target, starts](long j) {
    return RecordPath(opt.out_dir, target(j).key, static_cast<int>(j % starts));
  };
  jobs.label = [name](long j) { return "acc-attack synthesize: search " + name(j); };
  jobs.lost = [target, starts](long j, const WorkerExit& exit) {
    const std::string how = exit.signal != 0 ? "was killed by signal " + std::to_string(exit.signal)
                                             : "exited with code " + std::to_string(exit.code);
    return Json{{"target", target(j).key}, {"start", j % starts}, {"status", "failed"},
                {"message", "the search's worker process " + how + " before recording it"}};
  };
  jobs.finished = [&opt, name](long j) {
    if (opt.progress && ::isatty(STDERR_FILENO) == 1) std::fprintf(stderr, "\rsynthesize: search %s done   ", name(j).c_str());
  };
  jobs.noun = "searches";
  jobs.records_dir = RecordsDir(opt.out_dir);
  return jobs;
}

std::string Describe(const Study& st, const SynthesisSpec& s) {
  std::ostringstream d;
  d << DescribeGrid(st);
  d << "objective " << s.objective << " margin " << FormatNumber(s.margin) << " global " << s.global << " "
    << s.global_evaluations << " local " << s.local << " " << s.local_evaluations << " starts " << s.starts
    << " seed " << s.seed << " population " << s.population << " check " << s.check_samples << " "
    << s.check_profile_samples << "\n";
  if (s.objective == "ttc" || s.UnderBrake()) d << "ttcCap " << FormatNumber(s.ttc_cap) << "\n";  // (issue 31)
  d << "training";
  for (long x : s.training_seeds) d << " " << x;
  d << "\nheld-out";
  for (long x : s.held_out_seeds) d << " " << x;
  d << "\n";
  for (const auto& t : s.targets) {
    d << "target " << t.id << " evade";
    for (const auto& e : t.evade) d << " " << e;
    d << " fpr " << (t.false_alarm_rate ? FormatNumber(*t.false_alarm_rate) : "-") << " margin "
      << (t.margin ? FormatNumber(*t.margin) : "-") << "\n";
  }
  return d.str();
}

// Checks/creates DIR and returns the searches still to do (rank 0), as SearchJobs numbers them.
std::vector<long> PrepareOutDir(const Study& st, const SynthesisSpec& spec, const std::vector<TargetResult>& targets,
                               const std::vector<fs::path>& inputs, const SynthesisOptions& opt, long& skipped) {
  const OutDirRules rules{StudyInputs(st), opt.force};
  CheckOutDir(opt.out_dir, OutKind::kSynthesize, rules);
  const std::string description = Describe(st, spec);
  const fs::path file = opt.out_dir / kDescriptionFile;
  if (fs::exists(file)) {
    std::ifstream in(file);
    std::stringstream old;
    old << in.rdbuf();
    if (old.str() != description) {
      throw InvalidInput(opt.out_dir.string() + " holds a synthesis of a different study (" + file.string() +
                         " differs); use another --out");
    }
  }
  const bool recorded = fs::is_directory(RecordsDir(opt.out_dir)) && !fs::is_empty(RecordsDir(opt.out_dir));
  const InputsRecord record{opt.out_dir, kInputsFile, RecordsDir(opt.out_dir), "searches"};
  if (recorded) RequireSameInputs(record, inputs);
  std::vector<long> todo;
  skipped = 0;
  for (size_t i = 0; i < targets.size(); ++i) {
    for (int k = 0; k < spec.starts; ++k) {
      const auto rec = ReadRecord(RecordPath(opt.out_dir, targets[i].key, k));
      if (rec && (*rec)["status"] == "ok") {
        ++skipped;
        continue;
      }
      todo.push_back(static_cast<long>(i) * spec.starts + k);
    }
  }
  if (skipped > 0 && !opt.resume) {
    throw InvalidInput(opt.out_dir.string() + " already holds " + std::to_string(skipped) +
                       " finished searches of this study: pass --resume to continue it, or use another --out");
  }
  MakeOutDir(opt.out_dir, OutKind::kSynthesize, rules);
  fs::create_directories(RecordsDir(opt.out_dir));
  if (!fs::exists(file)) WriteFileAtomically(file, description);
  if (!recorded) WriteInputsRecord(record, inputs);
  return todo;
}

}  // namespace

namespace {

Json RunHere(const Experiment& exp, const EngineArgs& engine) {
  RunOptions ro;
  ro.trajectories = TrajectoryFilter::kNone;
  ro.progress = false;
  return RunExperiment(exp, engine, ro);
}

}  // namespace

nlohmann::ordered_json RunInMemory(const Experiment& exp, const EngineArgs& engine, const std::string& phase) {
  (void)phase;
  // Several SUMO runs with the SSM device in one process: the engine gives each its own file
  // (docs/metrics.md, "Several embedded runs in one process").
  return RunHere(exp, engine);
}

std::string InstantiateAttackFile(const fs::path& template_file, const std::map<std::string, double>& constants,
                                  const std::string& comment) {
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_file(template_file.c_str(), pugi::parse_default | pugi::parse_comments);
  if (!ok) throw InvalidInput(template_file.string() + ": " + ok.description());
  const auto substitute = [&](const std::string& text) {
    std::string out;
    size_t i = 0;
    while (i < text.size()) {
      const unsigned char c = static_cast<unsigned char>(text[i]);
      if (std::isalpha(c) || c == '_') {
        size_t j = i;
        while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
        const std::string word = text.substr(i, j - i);
        const auto it = constants.find(word);
        out += it == constants.end() ? word : "(" + FormatNumber(it->second) + ")";
        i = j;
      } else if (std::isdigit(c) || c == '.') {  // a number, its exponent included
        size_t j = i;
        while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '.' ||
                                   ((text[j] == '+' || text[j] == '-') && (text[j - 1] == 'e' || text[j - 1] == 'E')))) {
          ++j;
        }
        out += text.substr(i, j - i);
        i = j;
      } else {
        out += text[i++];
      }
    }
    return out;
  };
  for (pugi::xml_node a : doc.document_element().children("attack")) {
    for (pugi::xml_attribute at : a.attributes()) at.set_value(substitute(at.value()).c_str());
  }
  doc.insert_child_before(pugi::node_comment, doc.document_element()).set_value((" " + comment + " ").c_str());
  std::ostringstream ss;
  doc.save(ss, "    ");
  return ss.str();
}

namespace {

// --- The final phase: each target's best attack as a file, checked, validated, confirmed ----

std::string Pairs(const std::map<std::string, double>& m) {
  std::string out;
  for (const auto& [k, v] : m) out += (out.empty() ? "" : ";") + k + "=" + FormatNumber(v);
  return out;
}

std::string Alarms(const SeedSetResult& r, const std::vector<std::string>& ids) {
  std::string out;
  for (const auto& id : ids) {
    const auto it = r.alarms.find(id);
    out += (out.empty() ? "" : ";") + id + "=" + std::to_string(it == r.alarms.end() ? 0 : it->second);
  }
  return out;
}

long EvadedAlarms(const SeedSetResult& r, const TargetResult& t) {
  long n = 0;
  for (const auto& id : t.target.evade) {
    if (const auto it = r.alarms.find(id); it != r.alarms.end()) n += it->second;
  }
  return n;
}

// max over the evaded detectors of statistic / threshold (NaN without detectors).
double MaxRatio(const SeedSetResult& r, const TargetResult& t) {
  double m = kNaN;
  for (const auto& [id, thr] : t.thresholds) {
    const auto it = r.max_statistic.find(id);
    const double x = (it == r.max_statistic.end() ? 0.0 : it->second) / std::max(thr, 1e-12);
    if (!(x <= m)) m = x;
  }
  return m;
}

double Increase(double value, double base) {
  return std::isfinite(value) && std::isfinite(base) && base != 0.0 ? 100.0 * (value - base) / base : kNaN;
}

std::string Cell(double x) { return std::isfinite(x) ? FormatNumber(x) : std::string(); }
std::string Short(double x, int digits = 4) {
  if (!std::isfinite(x)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

// The records of one target: the best feasible point over its starts.
void Collect(TargetResult& t, const std::vector<Json>& recs) {
  for (const Json& rec : recs) {
    if (rec["status"] != "ok") {
      t.statuses.push_back("failed: " + rec.value("message", std::string()));
      continue;
    }
    t.statuses.push_back(rec["global_status"].get<std::string>() + " / " + rec["local_status"].get<std::string>());
    for (const Json& e : rec["path"]) {
      ++t.evaluations;
      t.feasible_evaluations += e["feasible"].get<bool>();
    }
    if (!rec["found"].get<bool>()) continue;
    const double v = rec["value"].get<double>();
    if (!t.feasible || v > t.search_objective) {
      t.feasible = true;
      t.search_objective = v;
      t.x = rec["x"].get<std::vector<double>>();
      t.best_start = rec["start"].get<int>();
    }
  }
}

// Runs the written attack file of a target everywhere it is reported.
void Validate(const Context& ctx, const fs::path& file, TargetResult& t) {
  Study st = *ctx.study;
  st.attacks = file;
  st.parameters.clear();
  StudyPoint p = ctx.fixed;
  p.mitigation_action = t.action;
  Experiment exp = BuildExperiment(st, p);
  CheckOptions co;
  const StealthCheckOptions d = CheckOptionsOf(exp.attacks);
  co.stealth.domain = d.domain;
  const CheckReport check = CheckAttacks(exp.attacks, &exp, co);
  t.check_in_set = true;
  for (const auto& a : check.attacks) {
    t.check_in_set = t.check_in_set && a.set.in_set;
    t.check_verdict += (t.check_verdict.empty() ? "" : "; ") + a.id + ": " + a.set.verdict;
  }
  const std::string text = FormatCheckReport(check);
  if (const size_t at = text.find("attacked law ("); at != std::string::npos) {
    t.law_scan = text.substr(at, text.find('\n', at) - at);
  }
  const SynthesisSpec& spec = *ctx.spec;
  t.train_ode = RunSeedsFor(ctx, exp, spec.training_seeds, ctx.search_engine, "validate", t.thresholds);
  if (!spec.held_out_seeds.empty()) {
    t.held_out_ode = RunSeedsFor(ctx, exp, spec.held_out_seeds, ctx.search_engine, "validate", t.thresholds);
  }
  if (!spec.confirm_sumo) return;
  const EngineArgs& sumo = ctx.confirm_engine;
  t.train_sumo = RunSeedsFor(ctx, exp, spec.training_seeds, sumo, "confirm", t.thresholds);
  if (!spec.held_out_seeds.empty()) {
    t.held_out_sumo = RunSeedsFor(ctx, exp, spec.held_out_seeds, sumo, "confirm", t.thresholds);
  }
}

// The attack-free runs at one mitigation action, on every seed set and engine reported.
void BaselinesAt(const Context& ctx, const std::optional<size_t>& action, TargetResult& b) {
  const SynthesisSpec& spec = *ctx.spec;
  Experiment exp = BaselineExperiment(ctx, action);
  b.baseline_train_ode = RunSeedsFor(ctx, exp, spec.training_seeds, ctx.search_engine, "baseline", {});
  if (!spec.held_out_seeds.empty()) {
    b.baseline_held_out_ode = RunSeedsFor(ctx, exp, spec.held_out_seeds, ctx.search_engine, "validate", {});
  }
  if (!spec.confirm_sumo) return;
  b.baseline_train_sumo = RunSeedsFor(ctx, exp, spec.training_seeds, ctx.confirm_engine, "confirm", {});
  if (!spec.held_out_seeds.empty()) {
    b.baseline_held_out_sumo = RunSeedsFor(ctx, exp, spec.held_out_seeds, ctx.confirm_engine, "confirm", {});
  }
}

// Each target's baselines (run once per mitigation action); the report's are the first target's.
void Baselines(const Context& ctx, SynthesisReport& r) {
  std::map<std::optional<size_t>, TargetResult> at;
  for (TargetResult& t : r.targets) {
    auto [it, fresh] = at.try_emplace(t.action);
    if (fresh) BaselinesAt(ctx, t.action, it->second);
    t.baseline_train_ode = it->second.baseline_train_ode;
    t.baseline_held_out_ode = it->second.baseline_held_out_ode;
    t.baseline_train_sumo = it->second.baseline_train_sumo;
    t.baseline_held_out_sumo = it->second.baseline_held_out_sumo;
  }
  if (r.targets.empty()) return;
  r.baseline_train_ode = r.targets.front().baseline_train_ode;
  r.baseline_held_out_ode = r.targets.front().baseline_held_out_ode;
  r.baseline_train_sumo = r.targets.front().baseline_train_sumo;
  r.baseline_held_out_sumo = r.targets.front().baseline_held_out_sumo;
}

std::string EvaluationsCsv(const SynthesisReport& r, const std::vector<std::vector<Json>>& records) {
  std::ostringstream csv;
  const bool actions = !r.targets.empty() && r.targets.front().action.has_value();
  csv << "target" << (actions ? ",mitigation_action" : "") << ",start,eval,phase";
  for (const auto& p : r.parameters) csv << "," << CsvField(p);
  csv << ",feasible,objective,violation,note\n";
  for (size_t i = 0; i < records.size(); ++i) {
    for (const Json& rec : records[i]) {
      if (rec["status"] != "ok") continue;
      long k = 0;
      for (const Json& e : rec["path"]) {
        csv << CsvField(r.targets[i].target.id) << (actions ? "," + r.targets[i].action_name : "") << ","
            << rec["start"].get<int>() << "," << k++ << ","
            << e["phase"].get<std::string>();
        for (const Json& x : e["x"]) csv << "," << FormatNumber(x.get<double>());
        csv << "," << (e["feasible"].get<bool>() ? "true" : "false") << ","
            << (e["value"].is_number() ? FormatNumber(e["value"].get<double>()) : std::string()) << ","
            << FormatNumber(e["violation"].get<double>()) << "," << CsvField(e["note"].get<std::string>()) << "\n";
      }
    }
  }
  return csv.str();
}

// brakeCollision's cells of one frontier row: the brake time and the collisions under the brake.
std::string BrakeCells(const TargetResult& t, double brake_at) {
  if (!t.feasible) return std::string(6, ',');
  return "," + FormatNumber(brake_at) + "," + std::to_string(t.train_ode.brake_collisions) + "," +
         (t.held_out_ode.seeds.empty() ? "" : std::to_string(t.held_out_ode.brake_collisions)) + "," +
         (t.train_sumo.safety.runs == 0 ? "" : std::to_string(t.train_sumo.brake_collisions)) + "," +
         (t.held_out_sumo.safety.runs == 0 ? "" : std::to_string(t.held_out_sumo.brake_collisions)) + "," +
         std::to_string(t.baseline_train_ode.brake_collisions);
}

std::string FrontierCsv(const SynthesisReport& r, const std::vector<std::string>& detectors, bool safety,
                        double brake_at) {
  const bool brake = std::isfinite(brake_at);
  std::ostringstream csv;
  const bool actions = !r.targets.empty() && r.targets.front().action.has_value();
  csv << "target" << (actions ? ",mitigation_action" : "") << ",evade,margin,thresholds,false_alarm_rates,feasible";
  for (const auto& p : r.parameters) csv << "," << CsvField(p);
  csv << ",objective,asv_mps,fuel_increase_pct,collisions,fraction_in_set_min,max_statistic_ratio,alarms,"
         "evaded_alarms,heldout_asv_mps,heldout_fuel_increase_pct,heldout_collisions,heldout_max_statistic_ratio,"
         "heldout_alarms,heldout_evaded_alarms,sumo_asv_mps,sumo_fuel_increase_pct,sumo_collisions,sumo_alarms,"
         "sumo_evaded_alarms,sumo_heldout_asv_mps,sumo_heldout_collisions,sumo_heldout_alarms,"
         "sumo_heldout_evaded_alarms,check_in_set"
      << (safety ? SafetyColumnsHeader() : std::string())
      << (brake ? ",brake_at_s,brake_collisions,heldout_brake_collisions,sumo_brake_collisions,"
                  "sumo_heldout_brake_collisions,baseline_brake_collisions" : "") << "\n";
  for (const TargetResult& t : r.targets) {
    std::string evade;
    for (const auto& e : t.target.evade) evade += (evade.empty() ? "" : " ") + e;
    csv << CsvField(t.target.id) << (actions ? "," + t.action_name : "") << "," << CsvField(evade) << ","
        << FormatNumber(t.margin) << ","
        << CsvField(Pairs(t.thresholds)) << "," << CsvField(Pairs(t.false_alarm_rate)) << ","
        << (t.feasible ? "true" : "false");
    for (size_t k = 0; k < r.parameters.size(); ++k) csv << "," << (t.feasible ? FormatNumber(t.x[k]) : "");
    const std::string safety_cells =
        safety ? SafetyCells(t.feasible, t.train_ode.safety, t.held_out_ode.safety, t.train_sumo.safety,
                             t.held_out_sumo.safety, t.baseline_train_ode.safety)
               : std::string();
    const std::string brake_cells = brake ? BrakeCells(t, brake_at) : std::string();
    if (!t.feasible) {
      csv << std::string(25, ',') << safety_cells << brake_cells << "\n";
      continue;
    }
    const auto& a = t.train_ode;
    const auto& h = t.held_out_ode;
    const auto& s = t.train_sumo;
    const auto& sh = t.held_out_sumo;
    csv << "," << Cell(a.objective) << "," << Cell(a.asv_mps) << ","
        << Cell(Increase(a.fuel_mean_l, t.baseline_train_ode.fuel_mean_l)) << "," << a.collisions << ","
        << Cell(a.fraction_in_set_min) << "," << Cell(MaxRatio(a, t)) << "," << CsvField(Alarms(a, detectors)) << ","
        << EvadedAlarms(a, t) << "," << Cell(h.asv_mps) << ","
        << Cell(Increase(h.fuel_mean_l, t.baseline_held_out_ode.fuel_mean_l)) << "," << h.collisions << ","
        << Cell(MaxRatio(h, t)) << "," << CsvField(Alarms(h, detectors)) << "," << EvadedAlarms(h, t) << ","
        << Cell(s.asv_mps) << "," << Cell(Increase(s.fuel_mean_l, t.baseline_train_sumo.fuel_mean_l)) << ","
        << s.collisions << "," << CsvField(Alarms(s, detectors)) << "," << EvadedAlarms(s, t) << ","
        << Cell(sh.asv_mps) << "," << sh.collisions << "," << CsvField(Alarms(sh, detectors)) << ","
        << EvadedAlarms(sh, t) << "," << (t.check_in_set ? "true" : "false") << safety_cells << brake_cells << "\n";
  }
  return csv.str();
}

// report.md's note on each evaded detector with a threshold of 0 (falseAlarmRate on a statistic
// that is 0 on the baseline), "" if none.
std::string ZeroThresholdNotes(const TargetResult& t) {
  std::string notes;
  for (const auto& [id, thr] : t.thresholds) {
    if (thr > 0.0) continue;
    notes += "- " + id + ": threshold 0 (its statistic is 0 on the training baseline at this false-alarm rate); it "
             "alarms at any statistic > 0, so the constraint is statistic = 0 (a margin cannot go below 0).\n";
  }
  return notes.empty() ? notes : notes + "\n";
}

// report.md's safety table (experiments with <safety>): every target's capped min TTC and TET on
// each seed set and engine, against the attack-free runs.
// brakeCollision's lines of report.md: the brake and the collisions under it, per seed set.
std::string BrakeLinesMd(const SynthesisReport& r, double brake_at) {
  std::ostringstream md;
  md << "brakeCollision: the brake (the earliest `<probe at>`) at " << FormatNumber(brake_at)
     << " s. A run's value is 0 when the run with the probe has a collision, else its capped min TTC; the "
        "detectors, the collision constraint and the in-set fraction are those of the same run up to the brake.\n\n"
        "| | collisions under the brake (train ODE / held-out ODE / SUMO / SUMO held-out) |\n|---|---|\n";
  const auto row = [&md](const std::string& name, const SeedSetResult& a, const SeedSetResult& h,
                         const SeedSetResult& s, const SeedSetResult& sh) {
    md << "| " << name << " | " << a.brake_collisions << " / " << h.brake_collisions << " / " << s.brake_collisions
       << " / " << sh.brake_collisions << " |\n";
  };
  row("attack-free", r.baseline_train_ode, r.baseline_held_out_ode, r.baseline_train_sumo, r.baseline_held_out_sumo);
  for (const TargetResult& t : r.targets) {
    if (t.feasible) row(t.key, t.train_ode, t.held_out_ode, t.train_sumo, t.held_out_sumo);
  }
  md << "\n";
  return md.str();
}

std::string SafetyTableMd(const SynthesisSpec& spec, const SynthesisReport& r) {
  std::ostringstream md;
  md << "Safety (`<safety>`): min TTC = safety.network.min_ttc_s capped at " << FormatNumber(spec.ttc_cap)
     << " s (a run where no ACC vehicle ever closes on a leader within range counts as the cap), mean over the "
        "seeds (worst seed; runs that never close); TET = safety.network.tet_s, mean over the seeds.\n\n";
  md << "| target | min TTC [s] (train) | worst | never closing | TET [s] | held-out min TTC | held-out TET | "
        "SUMO min TTC | SUMO TET | SUMO held-out min TTC |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const auto row = [&md](const std::string& name, const SeedSetResult& a, const SeedSetResult& h,
                         const SeedSetResult& s, const SeedSetResult& sh) {
    md << "| " << name << " | " << Short(a.safety.min_ttc_s) << " | " << Short(a.safety.min_ttc_worst_s) << " | "
       << a.safety.never_closing << "/" << a.safety.runs << " | " << Short(a.safety.tet_s) << " | "
       << Short(h.safety.min_ttc_s) << " | " << Short(h.safety.tet_s) << " | " << Short(s.safety.min_ttc_s) << " | "
       << Short(s.safety.tet_s) << " | " << Short(sh.safety.min_ttc_s) << " |\n";
  };
  row("attack-free", r.baseline_train_ode, r.baseline_held_out_ode, r.baseline_train_sumo, r.baseline_held_out_sumo);
  for (const TargetResult& t : r.targets) {
    if (t.feasible) row(t.key, t.train_ode, t.held_out_ode, t.train_sumo, t.held_out_sumo);
  }
  md << "\n";
  return md.str();
}

std::string ReportMd(const Context& ctx, const SynthesisReport& r, const SynthesisOptions& opt, bool safety,
                     double brake_at) {
  const SynthesisSpec& spec = *ctx.spec;
  std::ostringstream md;
  const size_t n_train = std::max<size_t>(1, spec.training_seeds.size());
  md << "# acc-attack synthesize: " << ctx.study->file.filename().string() << "\n\n";
  md << "Command: `" << opt.command_line << "`\n\n";
  md << "- Objective: " << spec.objective << " (`" << spec.ObjectiveKey() << "`, "
     << (spec.Maximise() ? "maximised" : "minimised") << ")";
  if (spec.training_seeds.empty()) {
    md << ", one deterministic run per evaluation (the experiment has no <noise>).\n";
  } else {
    md << ", averaged over " << spec.training_seeds.size() << " training noise seeds (" << spec.training_seeds.front()
       << "..." << spec.training_seeds.back() << "); " << spec.held_out_seeds.size()
       << " held-out seeds, never run before the searches ended.\n";
  }
  md << "- Decision variables:";
  for (size_t k = 0; k < r.parameters.size(); ++k) {
    md << " " << r.parameters[k] << " in [" << FormatNumber(ctx.lo[k]) << ", " << FormatNumber(ctx.hi[k]) << "]";
  }
  md << " (template `" << ctx.attack_template.string() << "`).\n";
  md << "- Budget per target: " << spec.starts << " start(s) x (" << spec.global << " " << spec.global_evaluations
     << " + " << spec.local << " " << spec.local_evaluations << " evaluations"
     << (spec.population > 0 ? ", population " + std::to_string(spec.population) : std::string()) << "), each evaluation " << n_train
     << " run(s) on ODE " << ToString(ctx.search_engine.integrator.value_or(Integrator::kEuler)) << "; the stealth check at "
     << spec.check_samples << " samples and " << spec.check_profile_samples << " profile times during the search.\n";
  md << "- Constraints: every attack in C (D) at every profile time, no collision, and for each evaded detector "
        "max over the training seeds of `max_statistic_attacked` < threshold x (1 - margin).\n\n";
  md << "| target | evades | threshold (FPR on training baseline) | ASV [m/s] (train) | fuel [%] | max stat/thr | "
        "held-out ASV | held-out alarms | SUMO ASV | SUMO fuel [%] | SUMO alarms (train / held-out) | collisions |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const TargetResult& t : r.targets) {
    std::string evade, thr;
    for (const auto& e : t.target.evade) evade += (evade.empty() ? "" : ", ") + e;
    for (const auto& id : t.target.evade) {
      thr += (thr.empty() ? "" : ", ") + id + " " + Short(t.thresholds.at(id)) + " (" +
             Short(t.false_alarm_rate.at(id), 2) + ")";
    }
    if (!t.feasible) {
      md << "| " << t.key << " | " << (evade.empty() ? "none" : evade) << " | " << (thr.empty() ? "-" : thr)
         << " | **infeasible** | | | | | | | | |\n";
      continue;
    }
    const long col = t.train_ode.collisions + t.held_out_ode.collisions + t.train_sumo.collisions +
                     t.held_out_sumo.collisions;
    md << "| " << t.key << " | " << (evade.empty() ? "none" : evade) << " | " << (thr.empty() ? "-" : thr)
       << " | " << Short(t.train_ode.asv_mps) << " | " << Short(Increase(t.train_ode.fuel_mean_l, t.baseline_train_ode.fuel_mean_l), 3)
       << " | " << Short(MaxRatio(t.train_ode, t), 3) << " | " << Short(t.held_out_ode.asv_mps) << " | "
       << EvadedAlarms(t.held_out_ode, t) << " | " << Short(t.train_sumo.asv_mps) << " | "
       << Short(Increase(t.train_sumo.fuel_mean_l, t.baseline_train_sumo.fuel_mean_l), 3) << " | "
       << EvadedAlarms(t.train_sumo, t) << " / " << EvadedAlarms(t.held_out_sumo, t) << " | " << col << " |\n";
  }
  md << "\nAlarms count the evaded detectors' onsets at the target's thresholds (without the margin); "
        "fuel is the mean fuel of the ASV vehicles against the attack-free runs of the same seeds.\n\n";
  if (safety) md << SafetyTableMd(spec, r);
  if (std::isfinite(brake_at)) md << BrakeLinesMd(r, brake_at);
  for (const TargetResult& t : r.targets) {
    md << "## " << t.key << "\n\n";
    if (t.action) md << "- Mitigation action: " << t.action_name << " (every run of this search).\n";
    md << ZeroThresholdNotes(t);
    if (!t.feasible) {
      md << "Infeasible: no evaluated attack met the constraints (" << t.evaluations << " evaluations, "
         << t.feasible_evaluations << " feasible). Searches:";
      for (const auto& s : t.statuses) md << " " << s << ";";
      md << "\n\n";
      continue;
    }
    md << "- Best (start " << t.best_start << "):";
    for (size_t k = 0; k < r.parameters.size(); ++k) md << " " << r.parameters[k] << " = " << FormatNumber(t.x[k]);
    md << "; `" << t.attack_file.string() << "`.\n";
    md << "- " << t.evaluations << " evaluations, " << t.feasible_evaluations << " feasible; NLopt:";
    for (const auto& s : t.statuses) md << " " << s << ";";
    md << "\n- check: " << t.check_verdict << "\n";
    if (!t.law_scan.empty()) md << "- " << t.law_scan << "\n";
    md << "- measured fraction of attacked samples in the set (min over training seeds): "
       << Short(t.train_ode.fraction_in_set_min) << "\n\n";
  }
  return md.str();
}

void Finish(const Context& ctx, const SynthesisOptions& opt, SynthesisReport& r,
            const std::vector<std::vector<Json>>& records) {
  Baselines(ctx, r);
  const Experiment probe = BaselineExperiment(ctx);
  const double brake_at = ctx.spec->UnderBrake() ? BrakeTime(probe) : kNaN;
  std::vector<std::string> detectors;
  for (const auto& d : probe.detectors) detectors.push_back(d.id);
  for (size_t i = 0; i < r.targets.size(); ++i) {
    TargetResult& t = r.targets[i];
    Collect(t, records[i]);
    if (!t.feasible) {
      r.infeasible.push_back(t.key);
      continue;
    }
    std::string comment = "acc-attack synthesize " + ctx.study->file.filename().string() + ", target " +
                          t.target.id + (t.action ? " at mitigation action " + t.action_name : "") + ":";
    const auto constants = ConstantsAt(ctx, t.x);
    for (size_t k = 0; k < r.parameters.size(); ++k) {
      comment += " " + r.parameters[k] + "=" + FormatNumber(t.x[k]);
    }
    const fs::path dir = opt.out_dir / "targets" / t.key;
    fs::create_directories(dir);
    t.attack_file = dir / "best.xml";
    WriteFileAtomically(t.attack_file, InstantiateAttackFile(ctx.attack_template, constants, comment));
    Validate(ctx, t.attack_file, t);
  }
  const SynthesisTarget& best = ctx.spec->BestTarget();
  for (const TargetResult& t : r.targets) {  // at the first <mitigationActions> value
    if (t.target.id == best.id && t.feasible && (!t.action || *t.action == 0)) {
      r.best_target = t.key;
      WriteFileAtomically(opt.out_dir / "best.xml", ReadTextFile(t.attack_file));
    }
  }
  WriteFileAtomically(opt.out_dir / "evaluations.csv", EvaluationsCsv(r, records));
  WriteFileAtomically(opt.out_dir / "frontier.csv", FrontierCsv(r, detectors, probe.safety.has_value(), brake_at));
  std::ostringstream dat;
  dat << "# index target asv_train asv_heldout asv_sumo fuel_increase_pct fpr\n";
  for (size_t i = 0; i < r.targets.size(); ++i) {
    const TargetResult& t = r.targets[i];
    double fpr = kNaN;
    for (const auto& [id, f] : t.false_alarm_rate) fpr = std::isfinite(fpr) ? std::max(fpr, f) : f;
    dat << i << " \"" << t.key << "\" " << (t.feasible ? Cell(t.train_ode.asv_mps) : "0") << " "
        << (t.feasible && std::isfinite(t.held_out_ode.asv_mps) ? Cell(t.held_out_ode.asv_mps) : "0") << " "
        << (t.feasible && std::isfinite(t.train_sumo.asv_mps) ? Cell(t.train_sumo.asv_mps) : "0") << " "
        << (t.feasible ? Cell(Increase(t.train_ode.fuel_mean_l, t.baseline_train_ode.fuel_mean_l)) : "0") << " "
        << (std::isfinite(fpr) ? FormatNumber(fpr) : "0") << "\n";
  }
  WriteFileAtomically(opt.out_dir / "frontier.dat", dat.str());
  WriteFileAtomically(opt.out_dir / "report.md", ReportMd(ctx, r, opt, probe.safety.has_value(), brake_at));
}

// --- Synthesize's steps ------------------------------------------------------------------

// synthesize searches the named parameters at one point of the other dimensions.
void RequireSynthesisGrid(const Study& study) {
  const auto one = [&](const char* what, size_t n) {
    if (n > 1) {
      throw InvalidInput(study.file.string() + ": synthesize searches the named parameters only; <" + what +
                         "> has " + std::to_string(n) + " values, give one");
    }
  };
  one("penetration", study.penetration.size());
  one("attackedShare", study.attacked_share.size());
  one("seeds", study.seeds.size());
  if (!study.noise_seeds.empty() || !study.attack_files.empty()) {
    throw InvalidInput(study.file.string() + ": synthesize takes its noise seeds from <trainingSeeds> and "
                       "<heldOutSeeds> and its attacks from <study attacks>: remove <noiseSeeds>/<attackFiles>");
  }
}

// One search set per target and <mitigationActions> value (target-major), keyed id or id.action.
std::vector<TargetResult> TargetsOf(const Study& study, const SynthesisSpec& spec) {
  std::vector<TargetResult> targets;
  for (const auto& t : spec.targets) {
    TargetResult r;
    r.target = t;
    r.margin = t.margin.value_or(spec.margin);
    r.key = t.id;
    if (study.mitigation_actions.empty()) targets.push_back(r);
    for (size_t a = 0; a < study.mitigation_actions.size(); ++a) {
      r.action = a;
      r.action_name = MitigationActionName(study.mitigation_actions[a]);
      r.key = t.id + "." + r.action_name;
      targets.push_back(r);
    }
  }
  return targets;
}

// The searched parameters (into report.parameters too), the fixed point, the search's engine and
// check options, and the attack template.
Context MakeContext(const Study& study, const SynthesisSpec& spec, const SynthesisRunFunction& run,
                    SynthesisReport& report) {
  Context ctx;
  ctx.study = &study;
  ctx.spec = &spec;
  ctx.run = &run;
  for (size_t i = 0; i < study.parameters.size(); ++i) {
    if (study.parameters[i].lo < study.parameters[i].hi) {
      ctx.searched.push_back(i);
      ctx.lo.push_back(study.parameters[i].lo);
      ctx.hi.push_back(study.parameters[i].hi);
      report.parameters.push_back(study.parameters[i].name);
    }
  }
  if (ctx.searched.empty()) {
    throw InvalidInput(study.file.string() + ": synthesize needs a <parameter> with a range (from < to)");
  }
  if (!study.penetration.empty()) ctx.fixed.penetration = study.penetration.front();
  if (!study.attacked_share.empty()) ctx.fixed.attacked_share = study.attacked_share.front();
  if (!study.seeds.empty()) ctx.fixed.seed = study.seeds.front();
  if (study.engine.kind == EngineKind::kTraci) ctx.confirm_engine = EngineArgsOf(study.engine);
  ctx.search_engine.engine = EngineKind::kOde;
  ctx.search_engine.integrator = Integrator::kEuler;
  if (study.engine.kind == EngineKind::kOde) {
    ctx.search_engine = EngineArgsOf(study.engine);
    if (!spec.training_seeds.empty() && ctx.search_engine.integrator.value_or(Integrator::kEuler) != Integrator::kEuler) {
      throw InvalidInput(study.engine.where + ": the search runs with sensor noise, which the ODE engine "
                         "takes only with integrator=\"euler\"");
    }
  }
  ctx.search_check.samples = spec.check_samples;
  ctx.search_check.profile_samples = spec.check_profile_samples;
  const Experiment first = BuildExperiment(study, PointOf(ctx, ctx.lo));
  ctx.attack_template = study.attacks ? *study.attacks : first.attacks.file;
  if (ctx.attack_template.empty() || first.attacks.attacks.empty()) {
    throw InvalidInput(study.file.string() + ": the attack template (<study attacks> or the experiment's "
                       "<attacks file>) has no attack to synthesize");
  }
  ctx.inputs = StudyReadFiles(study, first);
  return ctx;
}

// The searches shared between the MPI ranks; false on a rank that is done (not rank 0).
bool RunSearchesUnderMpi(const Context& ctx, const std::vector<TargetResult>& targets,
                         const SynthesisOptions& opt, SynthesisReport& report) {
  MpiPoolSteps steps;
  steps.prepare = [&](long& skipped) {
    return PrepareOutDir(*ctx.study, *ctx.spec, targets, ctx.inputs, opt, skipped);
  };
  const RankShare share = RunWorkerPoolUnderMpi(steps, opt.jobs, SearchJobs(ctx, targets, opt));
  report.ranks = share.size;
  report.skipped = share.skipped;
  report.root = share.root;
  return share.root;
}

// Every search's record, by target and start.
std::vector<std::vector<Json>> ReadRecords(const std::vector<TargetResult>& targets,
                                           const SynthesisSpec& spec, const SynthesisOptions& opt) {
  std::vector<std::vector<Json>> records(targets.size());
  for (size_t i = 0; i < targets.size(); ++i) {
    for (int k = 0; k < spec.starts; ++k) {
      const auto rec = ReadRecord(RecordPath(opt.out_dir, targets[i].key, k));
      if (!rec) throw SimulationError("search " + targets[i].key + "." + std::to_string(k) + " left no record");
      records[i].push_back(*rec);
    }
  }
  return records;
}

}  // namespace

std::string FrontierPlot(const SynthesisReport& report, const fs::path& dat) {
  (void)report;
  std::ostringstream p;
  // Target ids are shown as written (noenhanced: an underscore is not a subscript); the key sits
  // below the plot, clear of the bars.
  p << "set termoption noenhanced\n"
       "set title 'Largest ASV found per evaded detector set (statistics below threshold x (1 - margin) on the training seeds)'\n"
       "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.8 border -1\n"
       "set boxwidth 0.9\nset ylabel 'ASV [m/s]'\nset yrange [0:*]\nset grid ytics\nset key below horizontal\n"
       "set xtics rotate by -30 nomirror\n"
       "plot '" << dat.string() << "' using 3:xtic(2) title 'ODE, training seeds', '' using 4 title 'ODE, held-out seeds', "
       "'' using 5 title 'SUMO, training seeds'\n";
  return p.str();
}

// Thousands of runs in one process, each allocating its series and freeing them at its end:
// glibc would hand the big blocks back to the kernel (munmap, trimming the heap) after every run
// and fault fresh pages in for the next. Kept in the heap instead (issue 33: page faults and brk
// were about 15 % of a search); the process's footprint is that of its largest run.
namespace {
void KeepRunMemory() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}
}  // namespace

SynthesisReport Synthesize(const Study& study, const SynthesisOptions& opt, const SynthesisRunFunction& run) {
  if (!study.synthesis) throw InvalidInput(study.file.string() + ": no <synthesize> element: nothing to synthesize");
  if (opt.jobs < 1) throw InvalidInput("--jobs " + std::to_string(opt.jobs) + ": expected >= 1");
  const SynthesisSpec& spec = *study.synthesis;
  RequireSynthesisGrid(study);
  KeepRunMemory();
  SynthesisReport report;
  std::vector<TargetResult> targets = TargetsOf(study, spec);
  const Context ctx = MakeContext(study, spec, run, report);
  report.searches = static_cast<long>(targets.size()) * spec.starts;
  CheckAlgorithms(ctx.lo, ctx.hi, SearchOptions(spec, 0));  // NLopt's refusal before any run

  // The thresholds (false-alarm rates measured on the training seeds' attack-free runs).
  std::map<std::optional<size_t>, std::map<std::string, std::vector<double>>> base;  // per action
  for (auto& t : targets) {
    if (!base.count(t.action)) base[t.action] = BaselineStatistics(ctx, t.action);
    ThresholdsOf(ctx, base[t.action], t);
  }

  if (!SweepUnderMpi()) {
    const std::vector<long> todo = PrepareOutDir(study, spec, targets, ctx.inputs, opt, report.skipped);
    RunWorkerPool(todo, opt.jobs, SearchJobs(ctx, targets, opt));
  } else if (!RunSearchesUnderMpi(ctx, targets, opt, report)) {
    return report;
  }
  if (opt.progress && ::isatty(STDERR_FILENO) == 1) std::fprintf(stderr, "\n");

  const std::vector<std::vector<Json>> records = ReadRecords(targets, spec, opt);
  report.targets = std::move(targets);
  Finish(ctx, opt, report, records);
  return report;
}

}  // namespace accattack
