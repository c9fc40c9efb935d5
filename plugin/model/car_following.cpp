#include "model/car_following.h"

#include <algorithm>

#include "util/error.h"

namespace accattack {

namespace {
// Central difference of g at x with steps h and h/2, Richardson-extrapolated.
template <typename G>
double Central(G g, double x) {
  const double h = 1e-3 * std::max(1.0, std::fabs(x));
  const double d1 = (g(x + h) - g(x - h)) / (2.0 * h);
  const double d2 = (g(x + h / 2) - g(x - h / 2)) / h;
  return d2 + (d2 - d1) / 3.0;
}
}  // namespace

RdcPartials CarFollowingLaw::Linearise(const Observation& obs) const {
  const auto at = [&](double s, double dv, double v) {
    return Accel(Observation{s, dv, v, obs.has_leader});
  };
  RdcPartials out;
  out.f_s = Central([&](double x) { return at(x, obs.dv, obs.v); }, obs.s);
  out.f_dv = Central([&](double x) { return at(obs.s, x, obs.v); }, obs.dv);
  out.f_v = Central([&](double x) { return at(obs.s, obs.dv, x); }, obs.v);
  return out;
}

CfPartials CarFollowingLaw::LineariseCooperative(const Observation& obs, double vl) const {
  (void)obs;
  (void)vl;
  throw InvalidInput("no cooperative partials for the car-following law " + Name());
}

FollowerTransfer CarFollowingLaw::PlatoonTransfer(const Observation& eq, double lag_s) const {
  if (!UsesV2v()) {
    const RdcPartials r = Linearise(eq);
    return LaggedFollowerTransfer(GainsOf({r.f_s, r.f_dv, r.f_v, 0.0, 0.0}), lag_s, "partials");
  }
  const CfPartials d = LineariseCooperative(eq, eq.v + eq.dv);
  return LaggedFollowerTransfer(GainsOf(d), lag_s,
                                d.f_al != 0.0 ? "partials with the beacon's acceleration"
                                              : "partials");
}

}  // namespace accattack
