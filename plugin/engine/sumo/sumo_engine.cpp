#include "engine/sumo/sumo_engine.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "util/error.h"

namespace accattack {

namespace {
// Speed mode for a driven vehicle (SUMO docs, TraCI "speed mode"; SUMO-NOTES): SUMO's own
// safe speed (1), acceleration (2) and deceleration (4) limits off, so the session's pipeline
// owns car following; right of way at intersections (8) and braking for red lights (16) kept;
// bit 32 ("disregard foes already inside the intersection") clear, so those foes bind too. A
// command with a safe-speed cap adds bit 1 (SUMO's safe speed caps it).
constexpr int kControlledSpeedMode = 16 | 8;
constexpr int kSafeSpeedBit = 1;
// Leader look-up distance for the true spacing of every vehicle [m] (at least).
constexpr double kMinLeaderLookup = 250.0;

std::string Num(double x) { return FormatNumber(x); }

// SUMO joins --output-prefix to the folder of the file that names each output (an absolute
// prefix "/run/" turns cross/tls.xml into cross//run/tls.xml). A prefix that first climbs to
// the root ("../" more times than any folder is deep; ".." of "/" is "/") and then descends to
// the run folder lands every output there, whichever file named it: the sumocfg's tripinfo and
// log, an additional file's detectors, edgeData and tls states. The config's own output-prefix
// is kept after it (it names files, "TIME" included).
std::string OutputPrefixInto(const std::filesystem::path& dir, const std::string& config_prefix) {
  const std::filesystem::path abs = std::filesystem::absolute(dir).lexically_normal();
  const std::string rel = abs.relative_path().string();
  if (rel.find("TIME") != std::string::npos) {
    throw InvalidInput("output folder " + abs.string() +
                       ": SUMO replaces \"TIME\" in its output prefix by a time stamp, so SUMO's "
                       "outputs cannot be put in a folder whose path contains TIME; choose another --out");
  }
  std::string prefix;
  for (int i = 0; i < 64; ++i) prefix += "../";
  return prefix + rel + "/" + config_prefix;
}

constexpr const char* kSsmFile = "ssm.xml";  // <safety>: SUMO's SSM output, in DIR/sumo/

// The name SUMO writes the SSM output under in this run. SUMO 1.15 keeps process-wide state
// of its SSM device across embedded runs (Python runs several in one process): the names it has
// written a header to (a second run writing the same name got no <SSMLog> root), and an earlier
// file name, which later runs open again, empty, under their own output prefix (an absolute
// name there aborted the process: the first run's folder was gone). So each run with the
// device writes a name of its own (ssm.xml, then ssm.2.xml, ...), renamed to ssm.xml when SUMO
// has closed it, and after a run with the device every embedded run removes the empty SSM
// files SUMO opened in its folder (empty: not even SUMO's header; SsmStrays).
struct SsmNames {
  std::string name;  // this run's (empty: no device)
  bool strays = false;  // an earlier run of the process had the device
};
SsmNames SsmNamesOfThisRun(bool device) {
  static int runs = 0;  // the counterpart of SUMO's own static state
  SsmNames n{std::string(), runs > 0};
  if (!device) return n;
  ++runs;
  n.name = runs == 1 ? std::string(kSsmFile) : "ssm." + std::to_string(runs) + ".xml";
  return n;
}

// Removes the empty files "<prefix>ssm*.xml" next to `file` (<prefix>ssm.xml in DIR/sumo/).
void RemoveSsmStrays(const std::filesystem::path& file) {
  const std::string stem = file.filename().string().substr(0, file.filename().string().size() - 4);
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(file.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(stem, 0) == 0 && n.size() >= 4 && n.compare(n.size() - 4, 4, ".xml") == 0 &&
        e.is_regular_file(ec) && e.file_size(ec) == 0) {
      std::filesystem::remove(e.path(), ec);
    }
  }
}

std::string JoinComma(const std::vector<std::filesystem::path>& files) {
  std::string out;
  for (const auto& f : files) out += (out.empty() ? "" : ",") + std::filesystem::absolute(f).string();
  return out;
}
}  // namespace

SumoEngine::SumoEngine(const Experiment& exp, std::unique_ptr<SumoAdapter> sumo,
                       SumoEngineOptions opt)
    : SumoEngine(exp, *sumo, std::move(opt)) {
  owned_ = std::move(sumo);
}

SumoEngine::SumoEngine(const Experiment& exp, SumoAdapter& sumo, SumoEngineOptions opt)
    : exp_(exp), sumo_(&sumo), opt_(std::move(opt)) {
  const SumoScenario scenario =
      exp.scenario ? *exp.scenario : LoadSumoScenario(exp.sumo_config, exp.sumo_additional);
  // Vehicles the scenario defines (flows: about 50 each) for the size of the log.
  estimate_ = static_cast<double>(
      std::max<size_t>(1, scenario.vehicles.size() + 50 * scenario.flow_ids.size()));
  output_prefix_ = scenario.output_prefix;
  additional_files_ = scenario.additional_files;
  leader_range_ = kMinLeaderLookup;
  for (const auto& [id, spec] : exp.controllers) {
    leader_range_ = std::max(leader_range_, spec.controller->sensor_range_m());
  }
}

SumoEngine::~SumoEngine() = default;

std::vector<std::string> SumoEngine::StartArguments(const std::filesystem::path& sumo_outputs,
                                                    double end) const {
  const double dt = exp_.step_length;
  std::vector<std::string> args{"-c", exp_.sumo_config.string(),
                                "--step-length", Num(dt),
                                "--begin", "0",
                                "--end", Num(end + 10 * dt),
                                "--seed", std::to_string(exp_.seed),
                                "--collision.mingap-factor", "0",
                                "--collision.action", "warn",
                                "--no-step-log", "true",
                                "--verbose", "false",
                                "--duration-log.disable", "true",
                                "--xml-validation", "never"};
  if (!opt_.warnings) args.insert(args.end(), {"--no-warnings", "true"});
  if (!opt_.gui_settings.empty()) args.insert(args.end(), {"--gui-settings-file", std::filesystem::absolute(opt_.gui_settings).string()});
  args.insert(args.end(), {"--output-prefix", OutputPrefixInto(sumo_outputs, output_prefix_)});
  if (!exp_.sumo_additional.empty()) {
    args.insert(args.end(), {"--additional-files", JoinComma(additional_files_)});
  }
  const std::vector<std::string> ssm = SsmArguments();
  args.insert(args.end(), ssm.begin(), ssm.end());
  return args;
}

bool SumoEngine::AccByIdOnly() const {
  bool by_id = !exp_.acc.empty();
  for (const auto& a : exp_.acc) by_id = by_id && !a.vehicles.empty();
  return by_id;
}

bool SumoEngine::SsmDevice() const {
  return exp_.safety && !exp_.acc.empty() && exp_.safety_ssm.value_or(AccByIdOnly());
}

// <safety>: SUMO's SSM device (MSDevice_SSM) on the ACC vehicles, with the experiment's
// thresholds and range; its output goes to DIR/sumo/ssm.xml. A device on an ACC vehicle also
// tracks the vehicle behind it (SUMO's encounter type 3, FOLLOWING_LEADER). ACC vehicles named
// by id are equipped by name; with a rule by vType or share (decided at departure, after SUMO
// has built the vehicle's devices) only ssm="true" turns it on, and then every vehicle carries
// one: SUMO 1.15 assigns devices by name, by probability or by a vType/vehicle parameter of the
// scenario's own files (docs/metrics.md#sumos-ssm-device).
// The file is named without a folder: SUMO puts its --output-prefix (DIR/sumo/ and the
// scenario's own prefix) before it, as before every output. An absolute name broke the second
// embedded run of a process (Python): SUMO 1.15 aborted on a name made of the first run's
// folder and the second run's prefix.
std::vector<std::string> SumoEngine::SsmArguments() const {
  if (!SsmDevice()) return {};
  const SafetyThresholds& th = *exp_.safety;
  std::string ids;
  for (const auto& a : exp_.acc) {
    for (const auto& v : a.vehicles) ids += (ids.empty() ? "" : ",") + v;
  }
  // Lists comma-separated: libtraci starts sumo through a command line split at blanks.
  std::vector<std::string> args{"--device.ssm.measures", "TTC,DRAC,PET",
                                "--device.ssm.thresholds",
                                Num(th.ttc_s) + "," + Num(th.drac_mps2) + "," + Num(th.pet_s),
                                "--device.ssm.range", Num(th.range_m),
                                "--device.ssm.file", ssm_name_};
  if (AccByIdOnly()) {
    args.insert(args.end(), {"--device.ssm.explicit", ids});
  } else {
    args.insert(args.end(), {"--device.ssm.probability", "1"});
  }
  return args;
}

void SumoEngine::Start(const std::filesystem::path& sumo_outputs, double end) {
  std::filesystem::create_directories(sumo_outputs);
  if (opt_.connect) {
    sumo_->Connect(opt_.connect->first, opt_.connect->second);
    if (opt_.client_order) sumo_->SetOrder(*opt_.client_order);
  } else {
    const SsmNames names = SsmNamesOfThisRun(SsmDevice());
    if (names.strays) ssm_strays_ = sumo_outputs / (output_prefix_ + kSsmFile);
    if (!names.name.empty()) {
      ssm_name_ = names.name;
      ssm_written_ = sumo_outputs / (output_prefix_ + ssm_name_);
      ssm_file_ = sumo_outputs / (output_prefix_ + kSsmFile);
    }
    sumo_->Start(StartArguments(sumo_outputs, end));
  }
  started_ = true;
  CheckVehicleTypes();
  traffic_lights_ = sumo_->HasTrafficLights();
  loops_ = sumo_->InductionLoops();
  loop_vehicles_.assign(loops_.size(), {});
}

// vTypes named by the experiment or its attacks must exist once SUMO has loaded the scenario
// (the up-front check cannot see files it could not read).
void SumoEngine::CheckVehicleTypes() {
  const std::vector<std::string> loaded = sumo_->VehicleTypes();
  for (const auto& named : exp_.vtypes_named) {
    if (std::find(loaded.begin(), loaded.end(), named.vehicle) == loaded.end()) {
      throw InvalidInput(named.where + ": vType '" + named.vehicle +
                         "' is not defined by the scenario " + exp_.sumo_config.string() +
                         " (SUMO loaded " + std::to_string(loaded.size()) + " vTypes)");
    }
  }
}

double SumoEngine::StartTime() { return sumo_->Time(); }

void SumoEngine::Advance() {
  sumo_->Step();
  SumoStepEvents ev = sumo_->Events();
  events_.departed = std::move(ev.departed);
  events_.arrived = std::move(ev.arrived);
  events_.teleported = std::move(ev.teleported);
  events_.collisions = std::move(ev.collisions);
  // Visibility (getIDList's vehicles): a vehicle in a teleport is not on a lane.
  for (const std::string& id : events_.teleported) {
    if (const auto slot = SlotOf(id)) slots_[static_cast<size_t>(*slot)].visible = false;
  }
  for (const std::string& id : ev.teleport_ended) {
    if (const auto slot = SlotOf(id)) slots_[static_cast<size_t>(*slot)].visible = true;
  }
  for (size_t i = 0; i < loops_.size(); ++i) {
    for (auto& v : sumo_->InductionLoopVehicles(loops_[i])) loop_vehicles_[i].insert(std::move(v));
  }
}

std::optional<int> SumoEngine::SlotOf(const std::string& id) const {
  const auto it = slot_of_.find(id);
  if (it == slot_of_.end()) return std::nullopt;
  return it->second;
}

void SumoEngine::Admit(int slot, const std::string& id) {
  if (static_cast<size_t>(slot) >= slots_.size()) slots_.resize(static_cast<size_t>(slot) + 1);
  Vehicle& v = slots_[static_cast<size_t>(slot)];
  v = Vehicle{};
  v.id = id;
  v.visible = true;
  slot_of_[id] = slot;
}

// Colours of the Okabe-Ito palette (Okabe & Ito 2008, "Color Universal Design"), chosen to stay
// apart for people with a red-green colour deficiency, against SUMO's default yellow vehicles
// and white background: vermillion (attack active), blue (a detector alarms), reddish purple
// (driving a mitigation's fallback). kNormal gives the vehicle its own colour back.
void SumoEngine::Mark(int slot, VehicleMark mark) {
  Vehicle& v = slots_[static_cast<size_t>(slot)];
  if (!v.visible) return;
  if (!v.own_color) v.own_color = sumo_->Color(v.id);
  switch (mark) {
    case VehicleMark::kNormal: sumo_->SetColor(v.id, *v.own_color); break;
    case VehicleMark::kAttacked: sumo_->SetColor(v.id, {213, 94, 0, 255}); break;
    case VehicleMark::kAlarm: sumo_->SetColor(v.id, {0, 114, 178, 255}); break;
    case VehicleMark::kFallback: sumo_->SetColor(v.id, {204, 121, 167, 255}); break;
  }
}

void SumoEngine::Watch(int slot, unsigned what) {
  if (!opt_.getters) {
    sumo_->Watch(Id(slot), what, leader_range_);
  } else if (what & kReadLeader) {
    slots_[static_cast<size_t>(slot)].min_gap = sumo_->MinGap(Id(slot));
  }
}

VehicleLimits SumoEngine::Limits(int slot) {
  const std::string& id = Id(slot);
  return {sumo_->Decel(id), sumo_->EmergencyDecel(id)};
}

void SumoEngine::Leave(int slot) {
  Vehicle& v = slots_[static_cast<size_t>(slot)];
  slot_of_.erase(v.id);
  v = Vehicle{};
}

void SumoEngine::Release(int slot) {
  Vehicle& v = slots_[static_cast<size_t>(slot)];
  if (v.speed_mode) sumo_->Release(v.id);
  v.speed_mode.reset();
}

void SumoEngine::Read(const std::vector<SlotRead>& requests, std::vector<VehicleState>& states) {
  // After Watch: a subscription made at this step has its first results already.
  if (!opt_.getters) sumo_->FetchSubscriptions();
  for (const SlotRead& r : requests) {
    VehicleState& s = states[static_cast<size_t>(r.slot)];
    Vehicle& v = slots_[static_cast<size_t>(r.slot)];
    if (opt_.getters) {
      s.present = v.visible;
      if (s.present) sumo_->ReadGetters(v.id, r.what, leader_range_, v.min_gap, s, v.leader);
    } else {
      sumo_->ReadSubscribed(v.id, r.what, s, v.leader);  // requests come in ascending id order
    }
    if (s.present && s.valid && (r.what & kReadControl)) ReadControl(r.slot, r.what, s);
  }
  ResolveLeaders(requests, states);
}

// The leaders' slots and speeds, once every requested state of this step is read. The leader
// of a vehicle seldom changes, so its slot is remembered and only confirmed by its id (the one
// id compare per vehicle-step, where SUMO's id becomes a slot). Its speed: from its own state
// of this step (every admitted vehicle is read each step), else asked.
void SumoEngine::ResolveLeaders(const std::vector<SlotRead>& requests,
                                std::vector<VehicleState>& states) {
  for (const SlotRead& r : requests) {
    VehicleState& s = states[static_cast<size_t>(r.slot)];
    if (!s.present || !s.has_leader) {
      s.leader.reset();
      continue;
    }
    Vehicle& v = slots_[static_cast<size_t>(r.slot)];
    const std::optional<int> hint = v.leader_hint;
    if (!hint || slots_[static_cast<size_t>(*hint)].id != v.leader) v.leader_hint = SlotOf(v.leader);
    s.leader = v.leader_hint;
    const VehicleState* leader = s.leader ? &states[static_cast<size_t>(*s.leader)] : nullptr;
    s.leader_speed = leader != nullptr && leader->present ? leader->speed : sumo_->Speed(v.leader);
  }
}

void SumoEngine::ReadControl(int slot, unsigned what, VehicleState& s) {
  Vehicle& v = slots_[static_cast<size_t>(slot)];
  if (what & kReadPlace) {  // the junction area: where on its lane the vehicle is
    s.internal_lane = !s.lane.empty() && s.lane[0] == ':';
    if (s.lane != v.lane) {  // lane lengths: asked once per lane change, not per step
      v.lane = s.lane;
      v.lane_length = sumo_->LaneLength(s.lane);
    }
    s.to_lane_end = v.lane_length - s.pos;
  }
  s.signal = traffic_lights_ ? sumo_->NextSignalOf(v.id) : NextSignal{};
}

void SumoEngine::Command(int slot, const SpeedCommand& command) {
  Vehicle& v = slots_[static_cast<size_t>(slot)];
  const int mode = kControlledSpeedMode | (command.safe_speed_cap ? kSafeSpeedBit : 0);
  if (!v.speed_mode || mode != *v.speed_mode) {
    sumo_->TakeOver(v.id, mode);
    v.speed_mode = mode;
  }
  sumo_->SetSpeed(v.id, command.speed);
}

void SumoEngine::Close() {
  if (started_) sumo_->Close();
  started_ = false;
  // SUMO has closed its SSM output (docs/metrics.md#sumos-ssm-device): the empty files SUMO
  // opened under earlier runs' names go; this run's name becomes ssm.xml.
  if (!ssm_strays_.empty()) RemoveSsmStrays(ssm_strays_);
  if (!ssm_written_.empty() && ssm_written_ != ssm_file_ && std::filesystem::exists(ssm_written_)) {
    std::filesystem::rename(ssm_written_, ssm_file_);
  }
  ssm_written_.clear();
  ssm_strays_.clear();
}

EngineReport SumoEngine::Report() {
  EngineReport r;
  r.transport = sumo_->Transport();
  for (size_t i = 0; i < loops_.size(); ++i) {
    r.detector_vehicles[loops_[i]] = static_cast<long>(loop_vehicles_[i].size());
  }
  r.ssm_file = ssm_file_;
  return r;
}

}  // namespace accattack
