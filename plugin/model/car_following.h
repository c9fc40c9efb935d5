#pragma once

#include <memory>
#include <string>

#include "model/idm.h"
#include "model/observation.h"
#include "model/ovrv.h"

namespace accattack {

// A car-following law bound to its parameters. The maths lives in the pure functions
// OvrvAccel / IdmAccel; this only lets a controller hold either.
class CarFollowingLaw {
 public:
  virtual ~CarFollowingLaw() = default;
  virtual double Accel(const Observation& obs) const = 0;
  // Equilibrium spacing at speed v [m].
  virtual double EquilibriumSpacing(double v) const = 0;
  virtual std::string Name() const = 0;
};

class OvrvLaw final : public CarFollowingLaw {
 public:
  explicit OvrvLaw(const OvrvParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override { return OvrvAccel(obs, p_); }
  double EquilibriumSpacing(double v) const override { return OvrvEquilibriumSpacing(v, p_); }
  std::string Name() const override { return "OVRV"; }
  const OvrvParams& params() const { return p_; }

 private:
  OvrvParams p_;
};

class IdmLaw final : public CarFollowingLaw {
 public:
  explicit IdmLaw(const IdmParams& p) : p_(p) { p_.Validate(); }
  double Accel(const Observation& obs) const override { return IdmAccel(obs, p_); }
  double EquilibriumSpacing(double v) const override { return IdmEquilibriumSpacing(v, p_); }
  std::string Name() const override { return "IDM"; }
  const IdmParams& params() const { return p_; }

 private:
  IdmParams p_;
};

}  // namespace accattack
