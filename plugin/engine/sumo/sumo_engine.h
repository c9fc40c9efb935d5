#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "engine/engine.h"
#include "engine/sumo/sumo_adapter.h"
#include "io/experiment.h"

namespace accattack {

// How the SUMO engine talks to SUMO (acc-attack run --engine sumo|traci ...).
struct SumoEngineOptions {
  bool getters = false;        // one getter call per value (else one batch of subscriptions)
  bool warnings = false;       // let SUMO print its warnings
  // TraCI: attach to a running `sumo --remote-port PORT` instead of starting one, and this
  // client's order among several (Simulation::setOrder).
  std::optional<std::pair<std::string, int>> connect;
  std::optional<int> client_order;
  bool gui = false;  // sumo-gui: controlled vehicles are coloured by their VehicleMark
  std::string gui_settings;  // sumo-gui's --gui-settings-file (empty: none)
};

// SUMO as a passive engine (engine/engine.h) over the one adapter (embedded libsumo or
// libtraci). It keeps what only SUMO's side needs: each slot's id (and the id->slot map),
// whether SUMO still shows the vehicle (teleports), the speed mode it last set, lane lengths,
// each leader's slot, and the induction loops' vehicle counts.
class SumoEngine final : public Engine {
 public:
  // `exp` must outlive the engine. Reads the scenario's files for the up-front estimate.
  SumoEngine(const Experiment& exp, std::unique_ptr<SumoAdapter> sumo, SumoEngineOptions opt);
  // The same over an adapter the caller keeps (e.g. a decorator that watches the calls).
  SumoEngine(const Experiment& exp, SumoAdapter& sumo, SumoEngineOptions opt);
  ~SumoEngine() override;

  const char* Name() const override { return "sumo"; }
  double StepLength() const override { return exp_.step_length; }
  double VehicleEstimate() const override { return estimate_; }
  bool HasJunctions() const override { return true; }
  bool MayOverrideCommands() const override { return true; }
  void Start(const std::filesystem::path& sumo_outputs, double end) override;
  double StartTime() override;
  void Advance() override;
  const EngineEvents& Events() override { return events_; }
  void Admit(int slot, const std::string& id) override;
  std::optional<int> SlotOf(const std::string& id) const override;
  void Watch(int slot, unsigned what) override;
  std::string TypeOf(int slot) override { return sumo_->TypeOf(Id(slot)); }
  void SetType(int slot, const std::string& type) override { sumo_->SetType(Id(slot), type); }
  VehicleLimits Limits(int slot) override;
  void Leave(int slot) override;
  void Release(int slot) override;
  void Read(const std::vector<SlotRead>& requests, std::vector<VehicleState>& states) override;
  void Command(int slot, const SpeedCommand& command) override;
  bool ShowsMarks() const override { return opt_.gui; }
  void Mark(int slot, VehicleMark mark) override;
  void Close() override;
  EngineReport Report() override;

  SumoAdapter& adapter() { return *sumo_; }

 private:
  struct Vehicle {
    std::string id;
    bool visible = false;    // SUMO shows it (not in a teleport)
    std::optional<int> speed_mode;  // as last set (none: SUMO drives it)
    std::string lane;        // the lane whose length is cached
    double lane_length = 0.0;
    std::string leader;      // its leader's id at the last read (SUMO names leaders by id)
    std::optional<int> leader_hint;  // the slot its leader had at the last look-up
    double min_gap = 0.0;    // its vType's minGap [m] (getters: read once, after any setType)
    std::optional<Rgba> own_color;  // its colour before the first mark (sumo-gui)
  };
  const std::string& Id(int slot) const { return slots_[static_cast<size_t>(slot)].id; }
  void ResolveLeaders(const std::vector<SlotRead>& requests, std::vector<VehicleState>& states);
  void ReadControl(int slot, unsigned what, VehicleState& s);
  std::vector<std::string> StartArguments(const std::filesystem::path& sumo_outputs, double end) const;
  std::vector<std::string> SsmArguments() const;
  // SUMO's SSM device goes on: <safety> with ssm="true", or without ssm when every <acc> names
  // its vehicles by id (docs/metrics.md#sumos-ssm-device).
  bool SsmDevice() const;
  bool AccByIdOnly() const;  // every <acc> rule names its vehicles by id
  void CheckVehicleTypes();

  const Experiment& exp_;
  std::unique_ptr<SumoAdapter> owned_;
  SumoAdapter* sumo_;
  SumoEngineOptions opt_;
  double estimate_ = 1.0;
  std::string output_prefix_;  // the scenario's own output-prefix
  std::vector<std::filesystem::path> additional_files_;
  std::filesystem::path ssm_file_;  // <safety>: SUMO's SSM output (empty: no device)
  std::string ssm_name_;             // the name SUMO writes it under in this run
  std::filesystem::path ssm_written_;  // that file, renamed to ssm_file_ at Close
  std::filesystem::path ssm_strays_;   // where SUMO may open earlier runs' names, empty
  double leader_range_ = 0.0;
  bool started_ = false;
  bool traffic_lights_ = true;  // the network has some (else no next signal is asked for)
  std::vector<Vehicle> slots_;
  // The run's one id->slot map: events, the stepping API and a leader's first look-up.
  std::unordered_map<std::string, int> slot_of_;
  EngineEvents events_;
  std::vector<std::string> loops_;
  std::vector<std::set<std::string>> loop_vehicles_;
};

}  // namespace accattack
