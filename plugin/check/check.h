#pragma once

#include <complex>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/linearization.h"
#include "analysis/stealth_set.h"
#include "analysis/string_stability.h"
#include "check/channel_verdict.h"
#include "check/vehicle_string.h"
#include "io/attack_loader.h"
#include "io/experiment.h"

namespace accattack {

// Speed at which equilibrium and stability are analysed when neither --speed nor the
// experiment's <metrics referenceSpeed> gives one [m/s] (seed Section 4: 21 m/s).
inline constexpr double kDefaultCheckSpeed = 21.0;

struct CheckOptions {
  StealthCheckOptions stealth;
  // Where each domain bound came from, for the report ("default", "<file>:<line>",
  // "--s-range"). Same order as StealthDomain's fields.
  std::string s_range_source = "default";
  std::string dv_range_source = "default";
  std::optional<double> speed;  // [m/s], finite, >= 0; overrides the experiment's

  void Validate() const;
};

// One vehicle's car-following law linearised at its equilibrium (seed eq. 3.8-3.10, 3.21-3.22).
struct VehicleLinearisation {
  AttackedEquilibrium equilibrium;
  bool available = false;  // an equilibrium exists and the partials are finite
  AttackedPartials partials;
  std::string note;
};

// Local and string stability of the analysed vehicle, plus the experiment's mixed string.
struct StabilityAnalysis {
  VehicleLinearisation vehicle;
  // One follower behind a leader at constant speed (Eigen, 2x2).
  std::vector<std::complex<double>> eigenvalues;
  bool local_stable = false;  // every eigenvalue has a negative real part
  double criterion = std::numeric_limits<double>::quiet_NaN();  // f_v^2 - 2 f_dv f_v - 2 f_s
  // Locally stable and criterion >= 0 (a follower that is not stable cannot be string-stable).
  bool string_stable = false;
  PeakGain homogeneous_peak;  // closed-form sup |G(j omega)| of a string of such vehicles

  // The platoon's string stability with the controller's engine lag (actuatorLag) in the plant
  // and the law's own dynamics (CarFollowingLaw::PlatoonTransfer: memory, acceleration and
  // platoon-leader terms), docs/check.md. Shown when it is not the plain partials' G above (a
  // lag, or a law with its own transfer or a beacon-acceleration term).
  bool platoon_shown = false;
  std::string platoon_note;  // why it is not analysed, when shown but not analysed
  double lag_s = 0.0;
  FollowerTransfer platoon_transfer;
  std::vector<std::complex<double>> platoon_poles;  // roots of the transfer's denominator
  bool platoon_local_stable = false;
  PeakGain platoon_peak;
  bool platoon_string_stable = false;  // locally stable and sup |H| <= 1

  bool mixed_available = false;
  std::string mixed_note;
  std::string mixed_head;
  std::vector<std::string> mixed_followers;  // in order behind the head
  std::vector<std::string> mixed_roles;      // "attacked OVRV", "OVRV", "SUMO IDM", ...
  std::vector<RdcPartials> mixed_partials;
  std::vector<double> mixed_spacings;        // equilibrium spacing of each follower [m]
  PeakGain mixed_peak;                       // max_omega |prod G_i(j omega)|, head to tail
  // max over k of max_omega |G_1 ... G_k|: the worst amplification seen by any follower.
  PeakGain mixed_worst_prefix;
  std::string mixed_worst_prefix_vehicle;
  double mixed_max_real_eigenvalue = std::numeric_limits<double>::quiet_NaN();
  bool mixed_local_stable = false;
};

struct AttackCheck {
  std::string id;
  std::string where;  // "file:line"
  AttackType type = AttackType::kAdditive;
  std::vector<std::string> vehicles;
  StealthSetCheck set;
  // A message attack without value functions (delay, jam, ...): outside sets C and D, which are
  // for value functions of the readings; "stealthy" is not decided (JSON null, table "n/a").
  bool message_only = false;
  // Attacks not of the paper's form at every instant (a time profile, functions of tau, v or
  // the other measurement, the consistent pair): their description, the profile time at which
  // equilibrium and stability are analysed (the steady one), and the attacked law's own
  // conditions over a grid (ScanAttackedLaw), which C and D no longer imply for them.
  bool general = false;
  std::string description;
  double steady_tau = std::numeric_limits<double>::quiet_NaN();
  AttackedLawScan law_scan;
  std::string law_grid;  // the grid, in words
  std::string controller;  // description of the analysed controller
  StabilityAnalysis stability;
  std::vector<std::string> notes;
  // With an experiment that has detectors: the channels the attack touches and its verdict
  // per detector (check/channel_verdict.h).
  std::optional<ChannelReport> channels;
};

struct CheckReport {
  std::string attacks_file;
  std::string experiment_file;  // empty without --experiment
  CheckOptions options;
  double speed = kDefaultCheckSpeed;  // [m/s]
  std::string speed_source;
  std::string controller;  // the nominal (unattacked) controller analysed
  StabilityAnalysis nominal;
  std::string string_problem;  // why the mixed string is not analysed (if it is not)
  std::vector<std::string> string_order;  // head first
  std::vector<AttackCheck> attacks;
};

// `acc-attack check`: set membership, equilibrium shift and stability of every attack of
// `attacks`. With an experiment, each attack is analysed with the controller of the first
// vehicle it targets and inside the experiment's mixed string; without one, with the OVRV
// law of seed Table 2. Throws InvalidInput for invalid options or expressions that fail.
CheckReport CheckAttacks(const AttackSet& attacks, const Experiment* exp, const CheckOptions& opt);

// One JSON object: {"tool", ..., "nominal": {...}, "attacks": [{id, type, set, stealthy,
// violations: [{function, condition, at, derivative, ...}], equilibrium_spacing_m,
// string_stable, ...}]}. Non-finite numbers are written as null.
nlohmann::ordered_json CheckReportToJson(const CheckReport& report);

// The human-readable table.
std::string FormatCheckReport(const CheckReport& report);

}  // namespace accattack
