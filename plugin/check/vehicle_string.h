#pragma once

#include <string>
#include <vector>

#include "io/experiment.h"
#include "model/idm.h"

namespace accattack {

// The experiment's vehicles in string order (head first), as the analysis sees them.
struct StringVehicle {
  enum class Kind {
    kProfile,      // speed imposed by a <profile>
    kAcc,          // driven by an experiment <controller>
    kSumoIdm,      // left to SUMO, whose vType uses carFollowModel="IDM"
    kUnsupported,  // left to SUMO with a model this analysis cannot linearise
  };
  std::string id;
  Kind kind = Kind::kUnsupported;
  const AccController* controller = nullptr;  // kAcc
  std::string controller_id;                  // kAcc
  IdmParams idm;                              // kSumoIdm: from the route file's vType
  std::string source;  // "controller 'ovrv'", "vType 'hdv' (file:line)", ...
  std::string note;    // kUnsupported: why; kSumoIdm: which defaults were assumed
};
struct VehicleString {
  std::vector<StringVehicle> vehicles;  // head first
  std::string problem;  // non-empty: the string order could not be inferred
};

// Reads the string from the experiment's SUMO scenario: every vehicle must depart at the same
// time on the same first edge with a numeric departPos; the order is departPos descending.
// SUMO IDM parameters: s0 = minGap, T = tau, a = accel, b = decel, delta, v0 = min(maxSpeed,
// lane speed * speedFactor) (SUMO-NOTES.md), SUMO 1.15's passenger defaults where unset.
VehicleString ReadVehicleString(const Experiment& exp);

}  // namespace accattack
