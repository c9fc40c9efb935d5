#include "session/acc_stage.h"

#include <algorithm>
#include <cmath>

#include "attack/sensor_attack.h"
#include "util/error.h"
#include "util/seeded_hash.h"

namespace accattack {

namespace {
std::string Num(double x) { return FormatNumber(x); }

// The rule for a law's non-finite acceleration, the same at samples (every engine) and at the
// ODE integrator's stages between them: an error unless the vehicle's own controller says
// nonFiniteAccel="hold" (then Control has already commanded 0 and the recorder counts it).
void RequireFiniteAccel(const AccController& own, const std::string& vehicle, double t,
                        const Decision& d, const ControlStep& c, double own_accel) {
  if (!c.nonfinite_accel || own.nonfinite_accel() == NonFiniteAccel::kHold) return;
  throw SimulationError(NonFiniteAccelError(t, vehicle, d.controller->law(), c, d.input, own_accel));
}

// The V2V channel has links only for a law that reads beacons and for detectors (observer
// links): then every vehicle's position is read, as a beacon's sender or its receiver.
unsigned PositionReads(const Experiment& exp) {
  bool v2v = !exp.detectors.empty();
  for (const auto& [id, spec] : exp.controllers) v2v = v2v || spec.controller->law().UsesV2v();
  return v2v ? kReadPosition : 0u;
}
}  // namespace

VehicleStages::VehicleStages(const Experiment& exp, const RunPlan& plan, Engine& engine,
                             const std::function<void(const TrajectoryRow&, long k)>& on_row)
    : exp_(exp),
      plan_(plan),
      engine_(engine),
      on_row_(on_row),
      step_(plan.step),
      junctions_(engine.HasJunctions()),
      may_override_(engine.MayOverrideCommands()),
      position_reads_(PositionReads(exp)),
      assign_(exp.attacks) {
  if (engine.ShowsMarks()) marks_.emplace(engine);
}

VehicleStages::~VehicleStages() = default;

void VehicleStages::PlanAttacks(double end) {
  const std::vector<StartDeparture> known = engine_.StartDepartures();
  if (known.empty()) return;
  std::vector<const SensorAttack*> attacks;
  for (const StartDeparture& d : known) {
    const SensorAttack* attack = nullptr;
    // As Depart decides: the <acc> rule for its vType, the attack for the type it sets.
    if (const AccAssignment* rule = exp_.AccRuleFor(d.id, d.type)) {
      attack = assign_.Assign(d.id, rule->set_type.empty() ? d.type : rule->set_type);
    }
    planned_.push_back({d.id, attack});
    attacks.push_back(attack);
  }
  engine_.PlanAttacks(attacks, end);
}

void VehicleStages::Open(RunRecorder& rec) {
  rec_ = &rec;
  if (!exp_.detectors.empty()) {
    detection_ = std::make_unique<DetectionMonitor>(exp_.detectors, exp_.noise.seed);
  }
}

// ---------------------------------------------------------------------------------------------
// The vehicle table: departures, teleports, arrivals.

void VehicleStages::ApplyEvents(long k, double t, const EngineEvents& ev) {
  k_ = k;
  t_ = t;
  for (CollisionEvent c : ev.collisions) {
    c.time = t_;
    rec_->RecordCollision(c);
  }
  for (const std::string& id : ev.departed) Depart(id);
  for (const std::string& id : ev.teleported) {
    if (const std::optional<int> slot = engine_.SlotOf(id)) Teleported(*slot);
  }
  for (const std::string& id : ev.arrived) {
    if (const std::optional<int> slot = engine_.SlotOf(id)) Leave(*slot, /*arrived=*/true);
  }
}

// A teleported vehicle leaves control: the engine moves it, not the pipeline.
void VehicleStages::Teleported(int slot) {
  Slot& s = slots_[static_cast<size_t>(slot)];
  if (s.driver != Driver::kHuman || s.probe_v_at) engine_.Release(slot);
  s.driver = Driver::kHuman;
  s.acc = AccState{};
  s.profile = nullptr;
  s.probe = nullptr;
  s.probe_v_at.reset();
  s.sends_beacons = false;
  s.record.agg.teleported = true;
  if (s.record.acc && s.record.acc->mitigation) s.record.acc->mitigation->Close(t_);
  s.record.agg.restart = true;  // the next sample starts a new segment
}

void VehicleStages::Depart(const std::string& id) {
  int slot = 0;
  if (!free_.empty()) {
    slot = free_.back();
    free_.pop_back();
  } else {
    slot = static_cast<int>(slots_.size());
    slots_.emplace_back();
  }
  Slot& s = slots_[static_cast<size_t>(slot)];
  s = Slot{};
  s.id = id;
  s.departure = ++departures_;
  s.depart_k = k_;
  const auto pos = std::lower_bound(order_.begin(), order_.end(), id, [&](int a, const std::string& b) {
    return slots_[static_cast<size_t>(a)].id < b;
  });
  order_.insert(pos, slot);
  engine_.Admit(slot, id);
  std::string type = engine_.TypeOf(slot);
  unsigned what = kReadMotion | position_reads_;
  if (const AccAssignment* rule = exp_.AccRuleFor(id, type)) {
    AssignAcc(s, slot, *rule, type);
    what |= AccReads(s);
  } else if ((s.profile = exp_.ProfileFor(id)) != nullptr) {
    s.driver = Driver::kProfile;
    s.sends_beacons = s.profile->beacons;
  }
  s.probe = exp_.ProbeFor(id, type);  // its vType after an <acc setType>
  // Rows of trajectories.csv need place and leader.
  if (plan_.filter != TrajectoryFilter::kNone) {
    if (s.driver == Driver::kAcc || plan_.filter == TrajectoryFilter::kAll) what |= kReadPlace | kReadLeader;
  }
  engine_.Watch(slot, what);
  if (std::optional<VehicleRecord> before = rec_->Reopen(id)) {
    s.record = std::move(*before);  // the same id departs again
    s.record.agg.restart = true;
  } else {
    s.record.series = rec_->SeriesFor(id);
  }
  s.record.agg.type = type;
  s.decel = engine_.Limits(slot).decel;
}

void VehicleStages::AssignAcc(Slot& s, int slot, const AccAssignment& rule, std::string& type) {
  if (!rule.set_type.empty() && rule.set_type != type) {
    engine_.SetType(slot, rule.set_type);
    type = rule.set_type;
  }
  const ControllerSpec& spec = exp_.controllers.at(rule.controller);
  AccState& a = s.acc;
  s.driver = Driver::kAcc;
  a.controller = spec.controller.get();
  a.supervised = spec.sumo_supervisor;
  s.sends_beacons = a.controller->law().UsesV2v();
  a.law_state = a.controller->law().NewState();
  if (a.law_state) a.stage_state = a.controller->law().NewState();
  const VehicleLimits lim = engine_.Limits(slot);
  a.junction = {lim.decel, lim.emergency_decel};
  a.facts.safe.decel = lim.decel;
  a.facts.safe.emergency_decel = lim.emergency_decel;
  a.facts.safe.leader_decel = lim.decel;  // until a leader is seen
  a.facts.safe.step_s = step_;
  a.refuse_beyond_emergency = spec.refuse_beyond_emergency_decel;
  a.attack = AttackFor(s, type);
  a.noise_key = NoiseKey(static_cast<std::uint64_t>(exp_.noise.seed), s.id);
  if (a.attack) a.activation.emplace(*a.attack, s.id, t_);
  // Its V2V links: its law's (keyed as ever), then its crosscheck detectors' observer links.
  channel_.Open(slot);
  if (a.attack && a.attack->message()) a.message = std::make_shared<MessageSwitch>();
  if (a.controller->law().UsesV2v()) {
    channel_.AddLawLink(slot, a.controller->v2v(), a.noise_key ^ 0x5632u,
                        MessageDecorator(a, LinkTopology::kPredecessor));
  }
  if (a.controller->law().ReadsBeaconsOf(LinkTopology::kPlatoonLeader)) {
    channel_.AddLawLink(slot, a.controller->v2v(), a.noise_key ^ 0x504cu,
                        MessageDecorator(a, LinkTopology::kPlatoonLeader),
                        LinkTopology::kPlatoonLeader);
  }
  if (detection_) a.detectors.emplace(detection_->NewBank(s.id, &channel_, slot));
  if (exp_.mitigation) {
    FusionSigmas sigmas = fusion_sigmas_;  // the beacons' noise: that of the link fusion reads
    if (exp_.mitigation->action == FallbackKind::kFusion) {
      const int link = a.detectors->link[exp_.mitigation->fusion.beacon_index];
      sigmas.beacon_mps = channel_.Spec(slot, link).noise_mps;
    }
    a.mitigation = std::make_unique<VehicleMitigation>(*exp_.mitigation, fallback_.at(a.controller),
                                                       sigmas, step_);
  }
}

// Its message attack as a stage of its law link of `topology` (channel/message_stage.h); none
// when its attack has none or takes only the other topology's link (messageFrom).
decltype(LinkSpec::decorate) VehicleStages::MessageDecorator(const AccState& a,
                                                             LinkTopology topology) {
  if (!a.message) return {};
  const MessageAttack& m = *a.attack->message();
  const MessageAttack::From only = topology == LinkTopology::kPredecessor
                                       ? MessageAttack::From::kPredecessor
                                       : MessageAttack::From::kPlatoonLeader;
  if (m.from != MessageAttack::From::kEvery && m.from != only) return {};
  return [m, on = std::shared_ptr<const MessageSwitch>(a.message)](std::unique_ptr<LinkStage> radio)
             -> std::unique_ptr<LinkStage> {
    return std::make_unique<MessageStage>(std::move(radio), m, on);
  };
}

// The attack planned before the run for this departure, else the assigner's now.
const SensorAttack* VehicleStages::AttackFor(const Slot& s, const std::string& type) {
  if (s.departure > planned_.size()) return assign_.Assign(s.id, type);
  const PlannedAttack& p = planned_[s.departure - 1];
  if (p.vehicle != s.id) {
    throw SimulationError("the engine departed '" + s.id + "' where it announced '" + p.vehicle +
                          "' (Engine::StartDepartures)");
  }
  return p.attack;
}

void VehicleStages::Leave(int slot, bool arrived) {
  Slot& s = slots_[static_cast<size_t>(slot)];
  if (arrived) s.record.agg.arrive = t_;
  const auto pos = std::lower_bound(order_.begin(), order_.end(), s.id, [&](int a, const std::string& b) {
    return slots_[static_cast<size_t>(a)].id < b;
  });
  if (pos != order_.end() && *pos == slot) order_.erase(pos);
  rec_->Finish(s.id, std::move(s.record));
  engine_.Leave(slot);
  s = Slot{};
  free_.push_back(slot);
}

void VehicleStages::FinishAll() {
  for (const int slot : order_) {
    Slot& s = slots_[static_cast<size_t>(slot)];
    rec_->Finish(s.id, std::move(s.record));
  }
  order_.clear();
}

// What an ACC vehicle's pipeline needs read: its leader always; on roads with junctions its
// place and the distance to its lane's end if it is unsupervised (the junction area) and the
// next signal (the junction stage); its edge if its attack is triggered on one.
unsigned VehicleStages::AccReads(const Slot& s) const {
  unsigned what = kReadLeader;
  if (junctions_) what |= kReadControl | (s.acc.supervised ? 0u : kReadPlace);
  const auto* tr = s.acc.attack ? std::get_if<TriggeredSchedule>(&s.acc.attack->schedule()) : nullptr;
  if (tr != nullptr && tr->edge) what |= kReadEdge;
  return what;
}

// What is read of each vehicle this step: motion always; what the ACC vehicles' pipeline needs;
// lane, position and leader of the rows that will be written.
void VehicleStages::Read() {
  reads_.clear();
  const bool rows = plan_.RowsAt(k_);
  for (const int slot : order_) {
    const Slot& s = slots_[static_cast<size_t>(slot)];
    unsigned what = kReadMotion | position_reads_;
    const bool acc = s.acc.controller != nullptr;
    if (acc) what |= AccReads(s);
    if (rows && (acc || plan_.filter == TrajectoryFilter::kAll)) what |= kReadPlace | kReadLeader;
    reads_.push_back({slot, what});
  }
  if (states_.size() < slots_.size()) states_.resize(slots_.size());
  engine_.Read(reads_, states_);
}

// ---------------------------------------------------------------------------------------------
// One vehicle's step.

void VehicleStages::Act(bool apply, bool write_step) {
  for (const int slot : order_) ActOn(slot, apply, write_step);
}

void VehicleStages::ActOn(int slot, bool apply, bool write_step) {
  Slot& s = slots_[static_cast<size_t>(slot)];
  const VehicleState& st = states_[static_cast<size_t>(slot)];
  if (!st.present) return;
  if (!st.valid) {  // e.g. in a teleport: no state to record or to act on
    ++invalid_samples_;
    return;
  }
  VehicleAggregate& agg = s.record.agg;
  TrajectoryRow row;
  row.t = t_;
  row.vehicle = s.id;
  row.lane = st.lane;
  row.pos = st.pos;
  row.speed = st.speed;
  // A vehicle's first sample has no previous step: SUMO reports departSpeed / dt for a vehicle
  // inserted moving, which is not an acceleration (and overflows VT-Micro). The same after a
  // teleport: SUMO reports the jump as an acceleration (0 -> 33 m/s in a step, seen on the
  // freeway), which the vehicle never drove.
  row.accel = agg.samples == 0 || agg.restart ? 0.0 : st.accel;
  row.truth = st.Truth();
  const std::vector<std::uint8_t>* alarms = nullptr;
  const bool probed = apply && ProbeHolds(s);  // the probe commands it, not its driver
  if (s.driver == Driver::kAcc) {
    // A step the probe commanded is the probe's braking, not the controller's (not checked).
    row.beyond_emergency_decel = !s.probe_v_at && CheckEmergencyDecel(s, row, st);
    DriveAcc(slot, row, st, apply && !probed, alarms);
  } else if (s.driver == Driver::kProfile) {
    DriveProfile(slot, apply && !probed);
  }
  if (probed) Probe(slot, st);
  agg.time_loss_s = st.time_loss;
  if (row.accel < -s.decel - 1e-9) ++agg.hard_braking_steps;
  bool write = write_step;
  if (plan_.filter == TrajectoryFilter::kAcc) write = write && row.control.has_value();
  if (plan_.filter == TrajectoryFilter::kAttacked) write = write && row.attack != nullptr;
  rec_->Record(row, s.record, write, alarms);
  if (on_row_) on_row_(row, k_);
}

// No ACC vehicle of ours decelerates beyond its vType's emergencyDecel (SUMO holds its own
// vehicles there, finalizeSpeed): a realised step beyond it is a physics violation, counted per
// vehicle and, with beyondEmergencyDecel="error" (the default), the end of the run. The
// tolerance covers SUMO's snap of speeds below NUMERICAL_EPS_SPEED to 0.
constexpr double kEmergencyDecelTolerance = 1e-3;  // [m/s^2]

bool VehicleStages::CheckEmergencyDecel(const Slot& s, const TrajectoryRow& row,
                                        const VehicleState& st) const {
  const AccState& a = s.acc;
  const double limit = a.facts.safe.emergency_decel;
  if (!(row.accel < -limit - kEmergencyDecelTolerance)) return false;
  if (!a.refuse_beyond_emergency) return true;
  std::string cause = "its command";
  if (a.commanded && st.speed < *a.commanded - 1e-6) {
    cause = "SUMO, below the commanded " + Num(*a.commanded) + " m/s" +
            (a.supervised ? " (supervisor=\"sumo\": SUMO's safe speed of its vType)" : "");
  }
  throw SimulationError("vehicle '" + s.id + "' decelerated at " + Num(row.accel) +
                        " m/s^2 over the step to t = " + Num(t_) + " s (speed " +
                        Num(st.speed) + " m/s), beyond its vType's emergencyDecel " + Num(limit) +
                        " m/s^2; the speed was set by " + cause +
                        ". A physics violation: beyondEmergencyDecel=\"count\" on its "
                        "<controller> only counts it (docs/experiments.md)");
}

// The leader's vType decel for the law's safe-speed cap (SUMO: its apparentDecel), looked up
// when the leader changes.
void VehicleStages::UpdateLeaderFacts(AccState& a, const VehicleState& st) {
  const std::optional<DepartureId> leader = LeaderOf(st);
  if (!leader || leader == a.cap_leader) return;
  a.cap_leader = leader;
  a.facts.safe.leader_decel = slots_[static_cast<size_t>(*st.leader)].decel;
}

// sensor -> attack -> detectors -> decide -> law -> actuator -> supervisor -> command.
void VehicleStages::DriveAcc(int slot, TrajectoryRow& row, const VehicleState& st, bool apply,
                             const std::vector<std::uint8_t>*& alarms) {
  Slot& s = slots_[static_cast<size_t>(slot)];
  AccState& a = s.acc;
  const bool on = a.activation && a.activation->Update(t_, st.edge, row.truth);
  const AttackClock clock = on ? a.activation->Clock(t_) : AttackClock{};
  const NoiseDraw noise = exp_.noise.enabled() ? exp_.noise.Draw(a.noise_key, k_) : NoiseDraw{};
  if (a.message) *a.message = {on && !a.offsets, on ? clock.since_onset : 0.0};
  if (channel_.Listens(slot)) Receive(slot, st);
  Perception p = Perceive(*a.controller, row.truth, noise, a.attack, on,
                          a.offsets ? &*a.offsets : nullptr, clock, channel_.LawInput(slot));
  p.platoon_leader = channel_.LawInput(slot, LinkTopology::kPlatoonLeader);
  // What the vehicle received: the same V2V value attack on the beacons that arrived.
  if (on && !a.offsets) channel_.ApplyValueAttack(slot, *a.attack, clock);
  a.offsets.reset();
  a.last_perceived = p.perceived;
  if (detection_) {
    // A new leader is a new radar track; a step without one keeps the last seen.
    const std::optional<DepartureId> leader = LeaderOf(st);
    row.leader_changed = st.has_leader && leader != a.track;
    if (row.leader_changed) a.track = leader;
    alarms = Detect(slot, s, row, p, st);
    row.detectors = &*a.detectors;
  }
  const Decision d = a.mitigation ? Mitigate(s, p, row, alarms) : Decide(*a.controller, p);
  if (marks_) marks_->Show(slot, a.mark, p.attack_active, alarms, row.mitigation);
  a.own_accel = row.accel;  // 0 at the first sample, as SUMO's getAcceleration() after insertion
  if (a.controller->law().CapsSpeed()) UpdateLeaderFacts(a, st);
  const ControlStep c = Control(p, d, step_, a.law_state.get(), a.own_accel, &a.facts);
  RequireFiniteAccel(*a.controller, s.id, t_, d, c, a.own_accel);
  // The last step's segment held a non-finite acceleration only between its samples.
  row.stage_nonfinite_accel = a.stage_held_k == k_ - 1 && !a.sample_held;
  a.sample_held = c.nonfinite_accel;
  row.control = c;
  row.controller = a.controller;
  row.attack = a.attack;
  row.supervised = a.supervised;
  if (may_override_) {
    const bool overridden = a.commanded && st.speed < *a.commanded - 1e-6;
    row.supervisor_intervened = a.supervised && overridden;
    row.sumo_override = !a.supervised && overridden;
  }
  if (apply) Command(slot, a, row, st, c);
}

// actuator -> supervisor (the junction stage on roads with junctions) -> the engine's command.
void VehicleStages::Command(int slot, AccState& a, TrajectoryRow& row, const VehicleState& st,
                            const ControlStep& c) {
  Supervision sv{c.next_speed, a.supervised, false, false};
  if (junctions_) {
    const bool near = !a.supervised && InJunctionArea(st.internal_lane, st.to_lane_end, st.speed,
                                                      a.junction.decel_mps2);
    sv = Supervise(c.next_speed, st.speed, a.supervised, near, st.signal, a.junction, step_);
  }
  row.junction_supervised = sv.junction_supervised;
  row.junction_braking = sv.junction_braking;
  engine_.Command(slot, {sv.speed, sv.safe_speed_cap});
  a.commanded = sv.speed;
}

// The V2V stage (channel/v2v_channel.h): this receiver's links hear its current leader (a
// cooperative law's link only a vehicle that sends beacons: a law that reads them, or a
// <profile beacons="true">) and, for a law that reads it, its platoon leader. A new sender
// (another departure, or none) restarts a law's link of that topology.
void VehicleStages::Receive(int slot, const VehicleState& st) {
  Heard ahead;
  ahead.sender = channel_.SenderSlot(slot, st.leader, LeaderOf(st));
  ahead.in_range = st.has_leader;
  ahead.speed_mps = st.leader_speed;
  ahead.own_speed_mps = st.speed;
  ahead.own_pos = {st.x, st.y};
  if (ahead.sender >= 0) {
    const Slot& l = slots_[static_cast<size_t>(ahead.sender)];
    const VehicleState& ls = states_[static_cast<size_t>(ahead.sender)];
    ahead.cooperative = l.sends_beacons && ls.present && ls.valid;
    ahead.pos = {ls.x, ls.y};
    // Its realised acceleration, 0 where the engine's figure is not one (first sample).
    ahead.accel_mps2 = k_ > l.depart_k ? ls.accel : 0.0;
  }
  if (!channel_.HasLawLink(slot, LinkTopology::kPlatoonLeader)) {
    channel_.Step(slot, k_, t_, step_, ahead);
    return;
  }
  const std::optional<int> head_slot = PlatoonLeaderOf(slot);
  std::optional<std::uint64_t> identity;
  if (head_slot) identity = slots_[static_cast<size_t>(*head_slot)].departure;
  Heard head;
  head.sender = channel_.SenderSlot(slot, head_slot, identity, LinkTopology::kPlatoonLeader);
  head.own_speed_mps = st.speed;
  head.own_pos = ahead.own_pos;
  if (head.sender >= 0) {
    const Slot& l = slots_[static_cast<size_t>(head.sender)];
    const VehicleState& ls = states_[static_cast<size_t>(head.sender)];
    head.in_range = true;
    head.cooperative = true;  // the chain holds only beacon senders with a usable state
    head.speed_mps = ls.speed;
    head.pos = {ls.x, ls.y};
    head.accel_mps2 = k_ > l.depart_k ? ls.accel : 0.0;
  }
  channel_.Step(slot, k_, t_, step_, ahead, &head);
}

// A slot's vehicle sends beacons and has a usable state this step.
bool VehicleStages::SendsNow(int slot) const {
  const Slot& l = slots_[static_cast<size_t>(slot)];
  const VehicleState& ls = states_[static_cast<size_t>(slot)];
  return l.sends_beacons && ls.present && ls.valid;
}

// The platoon leader of `slot` at this step: the first vehicle of the unbroken string of
// beacon senders ahead of it. From its leader (within its range), go on to each one's own
// leader while that one is an ACC vehicle (the session reads its leader) whose leader sends
// beacons; the last reached. None when its leader sends no beacons (or it has none). A string
// that closes on itself (a ring) ends where it would revisit a vehicle.
std::optional<int> VehicleStages::PlatoonLeaderOf(int slot) const {
  const VehicleState& st = states_[static_cast<size_t>(slot)];
  if (!st.has_leader || !st.leader || !SendsNow(*st.leader)) return std::nullopt;
  int head = *st.leader;
  for (size_t hops = 0; hops < slots_.size(); ++hops) {
    const VehicleState& hs = states_[static_cast<size_t>(head)];
    if (slots_[static_cast<size_t>(head)].driver != Driver::kAcc || !hs.has_leader ||
        !hs.leader || *hs.leader == slot || !SendsNow(*hs.leader)) {
      break;
    }
    head = *hs.leader;
  }
  return head;
}

const std::vector<std::uint8_t>* VehicleStages::Detect(int slot, Slot& s, const TrajectoryRow& row,
                                                       const Perception& p, const VehicleState& st) {
  DetectorInput in;
  in.k = k_;
  in.t = t_;
  in.dt = step_;
  in.has_leader = p.perceived.has_leader;
  in.new_track = row.leader_changed;
  in.s = p.perceived.s;
  in.dv = p.perceived.dv;
  in.v = st.speed;
  in.truth = p.truth;
  in.attack = s.acc.attack;
  in.attack_active = p.attack_active;
  in.clock = p.clock;
  in.law = &s.acc.controller->law();
  // The crosscheck reads the channel's beacons of this vehicle (after its V2V value attack).
  return &detection_->Update(*s.acc.detectors, in, &channel_.Received(slot));
}

void VehicleStages::DriveProfile(int slot, bool apply) {
  if (!apply) return;
  const double v = slots_[static_cast<size_t>(slot)].profile->SpeedAt(t_ + step_);
  engine_.Command(slot, {v, false});
}

// From the first sample at or after `at`: v(t_k+1) = min(v_a, max(until, v_a - decel (k+1-k_a) dt))
// with v_a its speed at that sample k_a, computed from the anchor (no drift by summation). An
// ACC vehicle's pipeline still senses, detects and records; its command is this one.
void VehicleStages::Probe(int slot, const VehicleState& st) {
  Slot& s = slots_[static_cast<size_t>(slot)];
  if (!s.probe_v_at) {
    s.probe_v_at = st.speed;
    s.probe_k = k_;
  }
  const double v =
      s.probe->SpeedAfter(*s.probe_v_at, static_cast<double>(k_ + 1 - s.probe_k) * step_);
  engine_.Command(slot, {v, false});
  if (s.driver == Driver::kAcc) s.acc.commanded = v;
}

double VehicleStages::Accel(int slot, double t, double schedule_t, const Observation& truth) const {
  const AccState& a = slots_[static_cast<size_t>(slot)].acc;
  const bool on = a.attack != nullptr && a.attack->ActiveAt(schedule_t);
  // The time profile between samples: the onset and switch-off of this vehicle's on-interval
  // (set at the sample that starts the segment), at the stage's own time t.
  AttackClock clock;
  if (on && a.activation && std::isfinite(a.activation->onset())) {
    clock = {std::max(0.0, t - a.activation->onset()), std::max(0.0, a.activation->off_at() - t)};
  }
  Perception p =
      Perceive(*a.controller, truth, {}, a.attack, on, nullptr, clock, channel_.LawInput(slot));
  p.platoon_leader = channel_.LawInput(slot, LinkTopology::kPlatoonLeader);
  // A stage of the integrator: the law's memory moves at samples only.
  if (a.law_state) a.stage_state->CopyFrom(*a.law_state);
  const Decision d = Decide(*a.controller, p);
  // The vType's facts for the emergency floor (the safe-speed stage needs a step: not here).
  const ControlStep c = Control(p, d, 0.0, a.stage_state.get(), a.own_accel, &a.facts);
  RequireFiniteAccel(*a.controller, slots_[static_cast<size_t>(slot)].id, t, d, c, a.own_accel);
  if (c.nonfinite_accel) a.stage_held_k = k_;  // held: counted with the segment's step
  return c.accel_applied;
}

// ---------------------------------------------------------------------------------------------
// The stepping interface.

std::vector<StepObservation> VehicleStages::Observations() const {
  std::vector<StepObservation> out;
  for (const int slot : order_) {
    const Slot& s = slots_[static_cast<size_t>(slot)];
    const VehicleState& st = states_[static_cast<size_t>(slot)];
    if (s.driver != Driver::kAcc || !st.present || !st.valid) continue;
    StepObservation o;
    o.vehicle = s.id;
    o.truth = st.Truth();
    if (s.acc.last_perceived) {
      o.last_perceived = *s.acc.last_perceived;
      o.has_last = true;
    }
    out.push_back(std::move(o));
  }
  return out;
}

void VehicleStages::Falsify(const std::string& vehicle, NoiseDraw offsets) {
  const std::optional<int> slot = engine_.SlotOf(vehicle);
  if (!slot || slots_[static_cast<size_t>(*slot)].driver != Driver::kAcc) {
    throw InvalidInput("vehicle '" + vehicle + "' is not an ACC vehicle in the run at t = " +
                       Num(t_) + " s");
  }
  slots_[static_cast<size_t>(*slot)].acc.offsets = offsets;
}

}  // namespace accattack
