#pragma once

#include <functional>
#include <limits>

namespace accattack {

// A scalar function of one variable (an attack function g1(s), g2(dv), or a composition).
using ScalarFunction = std::function<double(double)>;

// Ridders' extrapolated finite differences (Numerical Recipes 3rd ed. §5.7): a tableau of
// difference quotients with steps h0, h0/c, h0/c^2, ... extrapolated to h -> 0 by Richardson,
// keeping the entry whose neighbours agree best. The disagreement is the error estimate.
struct DerivativeOptions {
  // First step [units of the variable], > 0. Absolute, so that features of scale ~0.05 (m or
  // m/s) are resolved anywhere in the domain; default 0.05.
  double initial_step = 0.05;
  // Ratio between successive steps (Ridders' CON) [-], > 1; default 1.4.
  double step_ratio = 1.4;
  // Rows of the tableau [-], in [2, 30]; default 14 (smallest step h0 / 1.4^13 ~ 6e-4).
  int max_rows = 14;
  // An estimate is trusted when error <= trust_tolerance * max(1, |value|) [-], > 0; default 1e-6.
  double trust_tolerance = 1e-6;

  void Validate() const;
};

struct DerivativeEstimate {
  double value = std::numeric_limits<double>::quiet_NaN();  // f'(x)
  double error = std::numeric_limits<double>::infinity();   // estimated |error| of value
  bool trusted = false;  // finite value with error within DerivativeOptions::trust_tolerance
  // Which difference quotient was used: 0 central, +1 forward, -1 backward (near the ends of
  // the interval f may be evaluated on).
  int side = 0;
};

// f'(x), evaluating f only inside [lo, hi] (either may be infinite): central differences where
// x +- h0 fits, one-sided ones (Richardson with all powers of h) at and next to the ends.
// Non-finite evaluations end the tableau; an estimate with no finite entry is untrusted NaN.
// Exceptions thrown by f propagate.
DerivativeEstimate Differentiate(const ScalarFunction& f, double x, double lo, double hi,
                                 const DerivativeOptions& opt = {});

}  // namespace accattack
