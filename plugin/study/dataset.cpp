#include "study/dataset.h"

#include <zlib.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/stealth_set.h"
#include "attack/message_attack.h"
#include "attack/sensor_attack.h"
#include "io/run_dir.h"
#include "util/csv.h"
#include "util/error.h"
#include "util/json_text.h"
#include "util/seeded_hash.h"

namespace accattack {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// Plain or gzip output, written to a temporary name and renamed into place.
class SampleSink {
 public:
  SampleSink(fs::path path, bool gzip) : path_(std::move(path)), tmp_(path_.string() + ".tmp"), gzip_(gzip) {
    if (gzip_) {
      gz_ = gzopen(tmp_.c_str(), "wb6");
      if (gz_ == nullptr) throw SimulationError("cannot write " + tmp_.string());
    } else {
      out_.open(tmp_, std::ios::binary | std::ios::trunc);
      if (!out_) throw SimulationError("cannot write " + tmp_.string());
    }
  }
  ~SampleSink() {
    if (gz_ != nullptr) gzclose(gz_);
    if (!committed_) {
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  void Write(const std::string& s) {
    if (gzip_) {
      if (!s.empty() && gzwrite(gz_, s.data(), static_cast<unsigned>(s.size())) == 0) {
        throw SimulationError("writing " + tmp_.string() + " failed");
      }
    } else {
      out_ << s;
    }
  }
  void Commit() {
    if (gzip_) {
      const int rc = gzclose(gz_);
      gz_ = nullptr;
      if (rc != Z_OK) throw SimulationError("writing " + tmp_.string() + " failed");
    } else {
      out_.close();
      if (!out_) throw SimulationError("writing " + tmp_.string() + " failed");
    }
    fs::rename(tmp_, path_);
    committed_ = true;
  }

 private:
  fs::path path_, tmp_;
  bool gzip_;
  gzFile gz_ = nullptr;
  std::ofstream out_;
  bool committed_ = false;
};

Json Columns(const std::vector<std::string>& detectors) {
  Json c = Json::array();
  const auto add = [&](const char* name, const char* unit, const char* what) {
    c.push_back({{"name", name}, {"unit", unit}, {"description", what}});
  };
  add("run", "-", "run index of the study (study-grid.txt; the split is by run)");
  add("vehicle", "-", "ACC vehicle id");
  add("t", "s", "simulation time");
  add("spacing_m", "m", "true bumper-to-bumper spacing to the leader (empty: no leader)");
  add("rel_speed_mps", "m/s", "true relative speed, leader minus own");
  add("perceived_spacing_m", "m", "spacing the controller was fed (noise and attack applied)");
  add("perceived_rel_speed_mps", "m/s", "relative speed the controller was fed");
  add("speed_mps", "m/s", "own speed (not attacked, not noisy)");
  add("accel_mps2", "m/s^2", "realised acceleration over the step ending at t");
  add("label", "0/1", "1 while the vehicle's attack was active, a message attack too (the ground truth)");
  add("attack_id", "-", "id of the vehicle's attack (empty: not attacked in this run)");
  add("attack_type", "-", "additive or multiplicative; a message attack alone: its kind (delay, "
      "jam, freeze, replay); empty: not attacked");
  add("attack_in_set", "0/1", "1 if acc-attack check puts the attack in the stealthy set (C or D) "
      "(empty: not attacked, or a message attack alone, which check does not decide)");
  add("law_spacing_m", "m", "spacing the car-following law was fed (a fallback's input; empty: no law ran)");
  add("law_rel_speed_mps", "m/s", "relative speed the car-following law was fed");
  add("beacon_speed_mps", "m/s", "leader speed of the V2V beacon the law was fed (empty: none)");
  add("beacon_accel_mps2", "m/s^2", "leader acceleration of that beacon");
  add("beacon_age_s", "s", "time since the leader sent that beacon");
  for (const auto& d : detectors) {
    const std::string name = "alarm_" + d;
    c.push_back({{"name", name}, {"unit", "0/1"}, {"description", "1 while detector " + d + " alarmed"}});
  }
  return c;
}

// The split: a seeded draw per run; at least one run in each part when there are two runs.
std::vector<char> SplitRuns(size_t runs, const DatasetOptions& opt, long* n_test) {
  std::vector<char> test(runs, 0);
  *n_test = 0;
  for (size_t i = 0; i < runs; ++i) {
    test[i] = UniformFromId(static_cast<std::uint64_t>(opt.split_seed) ^ 0xda7a5e7ull, std::to_string(i)) <
              opt.test_fraction;
    *n_test += test[i];
  }
  if (runs >= 2 && *n_test == 0) test.back() = 1, *n_test = 1;
  if (runs >= 2 && *n_test == static_cast<long>(runs)) test.front() = 0, --*n_test;
  return test;
}

std::string SampleHeader(const Study& study) {
  std::string header = "run,vehicle,t,spacing_m,rel_speed_mps,perceived_spacing_m,perceived_rel_speed_mps,"
                       "speed_mps,accel_mps2,label,attack_id,attack_type,attack_in_set,"
                       "law_spacing_m,law_rel_speed_mps,beacon_speed_mps,beacon_accel_mps2,beacon_age_s";
  for (const auto& d : study.detector_ids) header += "," + CsvField("alarm_" + d);
  return header + "\n";
}

// Opens a kept run's trajectories (into `in`) and returns its summary, which must be complete.
Json OpenRun(const fs::path& run_dir, long index, std::ifstream& in) {
  std::ifstream sj(run_dir / "summary.json");
  in.open(run_dir / "trajectories.csv");
  if (!sj || !in) {
    throw InvalidInput(run_dir.string() + ": run " + std::to_string(index) +
                       " has no trajectories.csv and summary.json (a failed run, or a sweep "
                       "without --keep-runs); rerun with --resume");
  }
  const Json summary = Json::parse(sj, nullptr, /*allow_exceptions=*/false);
  if (summary.is_discarded() || !summary.value("complete", false)) {
    throw InvalidInput(run_dir.string() + "/summary.json: run " + std::to_string(index) +
                       " is not complete; rerun the dataset with --resume");
  }
  return summary;
}

// Attacks of a run: id, type, set verdict.
struct RunAttacks {
  // attack id -> (type, in set: "1", "0", or "" for a message attack alone, which check does
  // not decide)
  std::map<std::string, std::pair<std::string, std::string>> attack_of;
  Json attacks = Json::array();  // the manifest's entries
};

// A message attack's manifest entry (attack/message_attack.h).
Json MessageJson(const MessageAttack& m) {
  Json j;
  j["kind"] = ToString(m.kind);
  j["from"] = m.from == MessageAttack::From::kEvery           ? "every"
              : m.from == MessageAttack::From::kPredecessor ? "predecessor"
                                                            : "platoonLeader";
  if (m.kind == MessageAttack::Kind::kDelay || m.kind == MessageAttack::Kind::kReplay) {
    j["delay_s"] = m.delay_s;
  }
  if (m.kind == MessageAttack::Kind::kDelay) j["delay_rate"] = m.delay_rate;
  if (m.kind == MessageAttack::Kind::kJam) j["loss"] = m.loss;
  return j;
}

// `verdicts` caches the stealth-set check by attack file + id + functions. An attack that is a
// message attack alone (no radar or V2V value function) has its kind as type and no verdict:
// its samples are attacked (label 1 while it is on) but set C is about radar functions.
RunAttacks DescribeAttacks(const Experiment& exp, std::map<std::string, bool>& verdicts) {
  RunAttacks r;
  for (const auto& a : exp.attacks.attacks) {
    const bool message_only = a->message() && !a->g1() && !a->g2() && !a->FalsifiesV2v();
    const std::string key = exp.attacks.file.string() + "#" + a->id() + "#" +
                            (a->g1() ? a->g1()->text() : "") + "#" + (a->g2() ? a->g2()->text() : "");
    auto it = verdicts.find(key);
    if (it == verdicts.end()) it = verdicts.emplace(key, CheckStealthSet(*a, StealthCheckOptions{}).in_set).first;
    const std::string type = message_only ? ToString(a->message()->kind) : ToString(a->type());
    r.attack_of[a->id()] = {type, message_only ? "" : (it->second ? "1" : "0")};
    Json entry = {{"id", a->id()},
                  {"type", type},
                  {"spacing", a->g1() ? Json(a->g1()->text()) : Json(nullptr)},
                  {"relative_speed", a->g2() ? Json(a->g2()->text()) : Json(nullptr)},
                  {"begin_s", a->window().begin},
                  {"end_s", a->window().end},
                  {"in_stealthy_set", message_only ? Json(nullptr) : Json(it->second)}};
    if (a->message()) entry["message"] = MessageJson(*a->message());
    r.attacks.push_back(std::move(entry));
  }
  return r;
}

// Vehicle id -> its attack's id, from the run's summary.
std::map<std::string, std::string> VehicleAttacks(const Json& summary) {
  std::map<std::string, std::string> vehicle_attack;
  if (summary.contains("acc_vehicles")) {
    for (const auto& [id, v] : summary["acc_vehicles"].items()) {
      if (v.contains("attack") && v["attack"].is_string()) vehicle_attack[id] = v["attack"].get<std::string>();
    }
  }
  return vehicle_attack;
}

struct RunCounts {
  long samples = 0;
  long attacked = 0;
};

// The ACC vehicles' rows of a run's trajectories, labelled, into the sink.
RunCounts WriteRunSamples(std::istream& in, const fs::path& traj, const Study& study, long index,
                          const RunAttacks& attacks,
                          const std::map<std::string, std::string>& vehicle_attack,
                          SampleSink& sink) {
  CsvReader reader(in, traj);
  std::vector<std::string> cols;
  reader.Next(cols);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < cols.size(); ++i) col[cols[i]] = i;
  for (const char* need : {"time", "vehicle", "speed_mps", "accel_mps2", "spacing_m", "rel_speed_mps",
                           "perceived_spacing_m", "perceived_rel_speed_mps", "attack_active",
                           "law_spacing_m", "law_rel_speed_mps", "beacon_speed_mps",
                           "beacon_accel_mps2", "beacon_age_s"}) {
    if (!col.count(need)) throw InvalidInput(traj.string() + ":1: no column " + need);
  }
  std::vector<size_t> extra_cols;  // what the law was fed and the beacon, as recorded
  for (const char* name : {"law_spacing_m", "law_rel_speed_mps", "beacon_speed_mps",
                           "beacon_accel_mps2", "beacon_age_s"}) {
    extra_cols.push_back(col[name]);
  }
  std::vector<size_t> alarm_cols;
  for (const auto& d : study.detector_ids) {
    if (!col.count("alarm_" + d)) throw InvalidInput(traj.string() + ":1: no column alarm_" + d);
    alarm_cols.push_back(col["alarm_" + d]);
  }
  const auto& attack_of = attacks.attack_of;
  RunCounts n;
  std::string out;
  std::vector<std::string> c;
  while (reader.Next(c)) {
    if (c.size() != cols.size()) continue;
    const std::string& active = c[col["attack_active"]];
    if (active.empty()) continue;  // not an ACC vehicle
    const std::string& vehicle = c[col["vehicle"]];
    const auto va = vehicle_attack.find(vehicle);
    const std::string attack_id = va == vehicle_attack.end() ? "" : va->second;
    const auto ao = attack_of.find(attack_id);
    out.clear();
    out += std::to_string(index) + "," + CsvField(vehicle) + "," + c[col["time"]] + "," + c[col["spacing_m"]] + "," +
           c[col["rel_speed_mps"]] + "," + c[col["perceived_spacing_m"]] + "," +
           c[col["perceived_rel_speed_mps"]] + "," + c[col["speed_mps"]] + "," + c[col["accel_mps2"]] + "," +
           active + "," + CsvField(attack_id) + "," + (ao == attack_of.end() ? "" : ao->second.first) + "," +
           (ao == attack_of.end() ? "" : ao->second.second);
    for (const size_t e : extra_cols) (out += ',') += c[e];
    for (size_t a : alarm_cols) out += "," + c[a];
    out += "\n";
    sink.Write(out);
    ++n.samples;
    n.attacked += active == "1";
  }
  return n;
}

// The manifest's entry of a run.
Json RunEntry(const Study& study, const StudyPoint& p, const Experiment& exp, const Json& attacks,
              bool test, const RunCounts& n) {
  Json r;
  r["run"] = p.index;
  r["split"] = test ? "test" : "train";
  Json params = Json::object();
  for (size_t i = 0; i < study.parameters.size(); ++i) params[study.parameters[i].name] = p.parameters[i];
  r["parameters"] = params;
  r["attack_file"] = exp.attacks.file.empty() ? Json(nullptr) : Json(exp.attacks.file.string());
  r["attacks"] = attacks;
  r["sumo_seed"] = exp.seed;
  r["noise"] = {{"spacing_m", exp.noise.sigma_s_m}, {"relative_speed_mps", exp.noise.sigma_dv_mps},
                {"seed", exp.noise.seed}};
  if (p.penetration) r["penetration"] = *p.penetration;
  if (p.attacked_share) r["attacked_share"] = *p.attacked_share;
  r["samples"] = n.samples;
  r["attacked_samples"] = n.attacked;
  return r;
}

Json Manifest(const Study& study, const DatasetOptions& opt, const DatasetReport& rep, long runs,
              long n_test, Json run_entries) {
  Json m;
  m["tool"] = "acc-attack";
  m["study"] = study.file.string();
  m["experiment"] = study.experiment.string();
  m["engine"] = ToString(study.engine.kind);
  m["samples_file"] = rep.samples_file.filename().string();
  m["samples"] = rep.samples;
  m["attacked_samples"] = rep.attacked;
  m["columns"] = Columns(study.detector_ids);
  m["split"] = {{"by", "run"}, {"test_fraction", opt.test_fraction}, {"seed", opt.split_seed},
                {"test_runs", n_test}, {"train_runs", runs - n_test}};
  m["runs"] = std::move(run_entries);
  return m;
}

}  // namespace

DatasetReport WriteDataset(const Study& study, const fs::path& dir, const DatasetOptions& opt) {
  if (!(opt.test_fraction > 0.0 && opt.test_fraction < 1.0)) {
    throw InvalidInput("--test-fraction " + FormatNumber(opt.test_fraction) + ": expected a share in (0, 1)");
  }
  const std::vector<StudyPoint> points = ExpandStudy(study);
  DatasetReport rep;
  rep.samples_file = dir / (opt.gzip ? "samples.csv.gz" : "samples.csv");
  rep.manifest_file = dir / "manifest.json";
  long n_test = 0;
  const std::vector<char> test = SplitRuns(points.size(), opt, &n_test);

  SampleSink sink(rep.samples_file, opt.gzip);
  sink.Write(SampleHeader(study));

  Json runs = Json::array();
  std::map<std::string, bool> verdicts;  // attack file + id -> in the stealthy set
  for (const StudyPoint& p : points) {
    const fs::path run_dir = dir / "runs" / std::to_string(p.index);
    std::ifstream in;
    const Json summary = OpenRun(run_dir, p.index, in);
    const Experiment exp = BuildExperiment(study, p);
    const RunAttacks attacks = DescribeAttacks(exp, verdicts);
    const RunCounts n = WriteRunSamples(in, run_dir / "trajectories.csv", study, p.index, attacks,
                                        VehicleAttacks(summary), sink);
    runs.push_back(RunEntry(study, p, exp, attacks.attacks, test[static_cast<size_t>(p.index)], n));
    rep.samples += n.samples;
    rep.attacked += n.attacked;
    ++rep.runs;
  }
  sink.Commit();
  const Json m = Manifest(study, opt, rep, static_cast<long>(points.size()), n_test, std::move(runs));
  WriteFileAtomically(rep.manifest_file, DumpJson(m, 2) + "\n");
  // A dataset written before with the other --gzip setting: its samples are stale now.
  std::error_code ec;
  fs::remove(dir / (opt.gzip ? "samples.csv" : "samples.csv.gz"), ec);
  rep.test_runs = n_test;
  return rep;
}

}  // namespace accattack
