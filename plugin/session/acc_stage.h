#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "attack/activation.h"
#include "channel/message_stage.h"
#include "channel/v2v_channel.h"
#include "detect/detection.h"
#include "engine/engine.h"
#include "io/attack_loader.h"
#include "io/experiment.h"
#include "pipeline/mitigation.h"
#include "pipeline/vehicle_pipeline.h"
#include "session/mark_sink.h"
#include "session/recorder.h"
#include "session/run_options.h"
#include "session/run_plan.h"

namespace accattack {

// The n-th departure of the run: tells the occupants of a reused slot apart (a leader that
// departed into a recycled slot is a new leader: a new radar track, a new V2V link).
using DepartureId = std::uint64_t;

// The run's vehicles and the stages of one vehicle's step, beside the loop that RunSession
// owns. The vehicle table: a slot per vehicle from its departure until it leaves (slots_,
// free_, order_), what the engine reads of each (reads_) and what it read (states_). The
// stages of an ACC vehicle: sensor -> attack -> detectors -> decide -> law -> actuator ->
// supervisor -> command -> record; the speed profiles; the law at the integrator's stages
// (StageLaw). Per vehicle-step work indexes by slot and compares no string.
class VehicleStages final : public StageLaw {
 public:
  // `exp`, `plan`, `engine` and `on_row` outlive the stages.
  VehicleStages(const Experiment& exp, const RunPlan& plan, Engine& engine,
                const std::function<void(const TrajectoryRow&, long k)>& on_row);
  ~VehicleStages() override;
  VehicleStages(const VehicleStages&) = delete;
  VehicleStages& operator=(const VehicleStages&) = delete;

  // Up-front: <mitigation> needs an engine that obeys commands; each controller's fallbacks.
  void CheckMitigation();
  // Up-front, for an engine that knows the vehicles it departs at its start: the attack each
  // will get, decided now by the run's one assigner and kept for its departure
  // (Engine::PlanAttacks; throws InvalidInput for attacks the engine cannot take).
  void PlanAttacks(double end);
  // At the start: rows and records go to `rec`; the detectors are made.
  void Open(RunRecorder& rec);
  // Sense, for step k at instant t: the engine's events, then what the engine reads.
  void ApplyEvents(long k, double t, const EngineEvents& ev);
  void Read();
  // Act: every vehicle in id order (`apply`: command the engine; else only record).
  void Act(bool apply, bool write_step);
  // The end: every vehicle still in the run hands its record to the recorder.
  void FinishAll();

  size_t vehicles() const { return order_.size(); }
  long invalid_samples() const { return invalid_samples_; }
  const DetectionMonitor* detection() const { return detection_.get(); }
  // The stepping interface (RunSession::Observations, RunSession::Falsify).
  std::vector<StepObservation> Observations() const;
  void Falsify(const std::string& vehicle, NoiseDraw offsets);

 private:
  // What acc-attack does with one vehicle, decided at its departure.
  enum class Driver { kHuman, kAcc, kProfile };
  struct AccState {
    const AccController* controller = nullptr;
    const SensorAttack* attack = nullptr;
    std::optional<AttackActivation> activation;
    // Its message attack's switch (null: its attack has none), set each step before its links
    // run; the MessageStage of each attacked law link reads it.
    std::shared_ptr<MessageSwitch> message;
    bool supervised = false;        // supervisor="sumo"
    JunctionLimits junction;        // the vType's decel and emergencyDecel
    // The safe-speed and actuator stages' facts (its vType; its leader's decel, looked up when
    // the leader changes, for a law with a safe-speed cap: sumoSemantics).
    VehicleFacts facts;
    std::optional<DepartureId> cap_leader;
    bool refuse_beyond_emergency = true;  // beyondEmergencyDecel="error"
    std::uint64_t noise_key = 0;    // its sensor noise stream (<noise>)
    std::optional<double> commanded;  // speed imposed for the end of the last step [m/s]
    VehicleMark mark = VehicleMark::kNormal;  // as last shown (engines that show marks)
    // The leader last seen (a new radar track on a change; none: no leader seen yet).
    std::optional<DepartureId> track;
    std::optional<Observation> last_perceived;
    std::optional<DetectorBank> detectors;
    std::optional<NoiseDraw> offsets;  // Falsify() for the next step
    // <mitigation>: its decision stage (held by pointer: a slot moves without throwing).
    std::unique_ptr<VehicleMitigation> mitigation;
    MitigationOutcome decided;                    // this step's (the row points at it)
    // Its law's memory (NewState at departure; null: none) and the integrator stages' scratch.
    std::unique_ptr<LawState> law_state, stage_state;
    double own_accel = 0.0;  // realised acceleration over the last step, as the law read it
    // nonFiniteAccel="hold" between samples (rk4, dopri5): the segment (its start sample k)
    // whose integrator stages met a non-finite acceleration (none yet), and whether the law
    // was non-finite at the last sample itself (then that step is counted already).
    mutable std::optional<long> stage_held_k;
    bool sample_held = false;
  };
  struct Slot {
    std::string id;
    DepartureId departure = 0;
    Driver driver = Driver::kHuman;
    AccState acc;                           // kAcc
    const SpeedProfile* profile = nullptr;  // kProfile
    double decel = 0.0;                     // vType decel [m/s^2] (hard braking beyond it)
    // <probe>: its emergency brake (null: none), chosen at departure; the speed it drove at the
    // sample the probe took hold and that sample (none: not yet).
    const ProbeSpec* probe = nullptr;
    std::optional<double> probe_v_at;
    long probe_k = 0;
    bool sends_beacons = false;  // its followers' cooperative laws receive its state (V2V)
    long depart_k = 0;           // the step it departed at (its first sample has no accel)
    VehicleRecord record;
  };

  double Accel(int slot, double t, double schedule_t, const Observation& truth) const override;
  // The departure of the vehicle that leads `st` (none: no leader).
  std::optional<DepartureId> LeaderOf(const VehicleState& st) const {
    if (!st.leader) return std::nullopt;
    return slots_[static_cast<size_t>(*st.leader)].departure;
  }
  void Depart(const std::string& id);
  void AssignAcc(Slot& s, int slot, const AccAssignment& rule, std::string& type);
  const SensorAttack* AttackFor(const Slot& s, const std::string& type);
  static decltype(LinkSpec::decorate) MessageDecorator(const AccState& a, LinkTopology topology);
  void Teleported(int slot);
  void Leave(int slot, bool arrived);
  unsigned AccReads(const Slot& s) const;
  bool SendsNow(int slot) const;
  std::optional<int> PlatoonLeaderOf(int slot) const;
  void ActOn(int slot, bool apply, bool write_step);
  bool CheckEmergencyDecel(const Slot& s, const TrajectoryRow& row, const VehicleState& st) const;
  void UpdateLeaderFacts(AccState& a, const VehicleState& st);
  void DriveAcc(int slot, TrajectoryRow& row, const VehicleState& st, bool apply,
                const std::vector<std::uint8_t>*& alarms);
  void Command(int slot, AccState& a, TrajectoryRow& row, const VehicleState& st,
               const ControlStep& c);
  void Receive(int slot, const VehicleState& st);
  const std::vector<std::uint8_t>* Detect(int slot, Slot& s, const TrajectoryRow& row,
                                          const Perception& p, const VehicleState& st);
  // The decision stage with <mitigation> (session/mitigation_stage.cpp).
  Decision Mitigate(Slot& s, const Perception& p, TrajectoryRow& row,
                    const std::vector<std::uint8_t>* alarms);
  void DriveProfile(int slot, bool apply);
  // The probe stage (docs/experiments.md#probe): does it hold the vehicle at this sample, and
  // its command (in place of its driver's).
  bool ProbeHolds(const Slot& s) const {
    return s.probe != nullptr && t_ >= s.probe->at_s - 1e-9 * step_;
  }
  void Probe(int slot, const VehicleState& st);

  const Experiment& exp_;
  const RunPlan& plan_;
  Engine& engine_;
  const std::function<void(const TrajectoryRow&, long k)>& on_row_;
  const double step_;
  const bool junctions_;  // engine_.HasJunctions()
  const bool may_override_;  // engine_.MayOverrideCommands()
  // kReadPosition for every vehicle when the run's V2V channel may have links (a law that
  // reads beacons, or a detector): the beacons' and the receivers' positions; else 0.
  const unsigned position_reads_;
  std::optional<MarkSink> marks_;  // engines that show marks
  RunRecorder* rec_ = nullptr;
  std::unique_ptr<DetectionMonitor> detection_;
  std::map<const AccController*, FallbackControllers> fallback_;  // <mitigation>, per controller
  FusionSigmas fusion_sigmas_;
  AttackAssigner assign_;
  // PlanAttacks: the attack of the n-th departure (ids checked at the departure).
  struct PlannedAttack {
    std::string vehicle;
    const SensorAttack* attack = nullptr;
  };
  std::vector<PlannedAttack> planned_;

  std::vector<Slot> slots_;
  std::vector<int> free_;
  std::vector<int> order_;  // active slots in ascending id order (SUMO's getIDList order)
  std::vector<SlotRead> reads_;
  V2vChannel channel_;  // every V2V link: the laws', the detectors' observer links
  std::vector<VehicleState> states_;
  DepartureId departures_ = 0;
  long k_ = -1;      // the sensed step
  double t_ = 0.0;   // the sensed instant [s]
  long invalid_samples_ = 0;
};

}  // namespace accattack
