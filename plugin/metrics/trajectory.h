#pragma once

#include <map>
#include <string>
#include <vector>

namespace accattack {

// One vehicle's recorded samples, in time order. accel[k] is the acceleration realised over
// the step ending at t[k] ((v[k] - v[k-1]) / dt in the stepped engines, 0 at departure).
struct VehicleSeries {
  std::vector<double> t;      // [s]
  std::vector<double> v;      // [m/s]
  std::vector<double> accel;  // [m/s^2]
  void Append(double time, double speed, double acceleration) {
    t.push_back(time);
    v.push_back(speed);
    accel.push_back(acceleration);
  }
};

// A recorded run: vehicle id -> its series. Metrics are pure functions of this.
struct Trajectory {
  std::map<std::string, VehicleSeries> vehicles;
};

// A collision as the simulator reported it (first contact of each pair).
struct CollisionEvent {
  double time = 0.0;  // [s]
  std::string collider;
  std::string victim;
};

}  // namespace accattack
