#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "attack/profile.h"

namespace accattack {

// Where an attack function is evaluated: the (sensed) measurements, own speed and the time
// since the attack's onset.
struct AttackPoint {
  double s = 0.0;    // spacing [m]
  double dv = 0.0;   // relative speed [m/s]
  double v = 0.0;    // own speed [m/s]
  double tau = 0.0;  // time since onset [s]
  double vl = 0.0;   // the V2V beacon's leader speed [m/s] (leaderSpeed attacks)
  double al = 0.0;   // the V2V beacon's leader acceleration [m/s^2] (leaderAccel attacks)
};

// An attack function g of one measurement, its `variable` (s for g1, dv for g2), e.g.
// "0.4*sin(s) - 0.5*s". Three kinds:
//   - a muParser expression; it may also read the other variables of an AttackPoint (s, dv, v,
//     tau) when they are allowed at compile time, and named constants (study parameters);
//   - a piecewise-linear table of its variable (exact slopes, linear beyond the end knots);
//   - a function given as code (the Python API's callables g1(s), g2(dv)).
// Movable, not copyable; not thread-safe (one per thread).
class Expression {
 public:
  // One variable only. Throws InvalidInput: "cannot parse expression '<text>': <reason> at
  // position N", "unknown variable 'x' in expression '<text>' (allowed: s)", and for what
  // muParser accepts but is no function: an assignment (s=5) and a comma list (1,2).
  static Expression Compile(const std::string& text, const std::string& variable,
                            const std::map<std::string, double>& constants = {});
  // `variable` plus those of `extra` (a subset of s, dv, v, tau) that the text mentions; a
  // constant of the same name as one of them is an error.
  static Expression Compile(const std::string& text, const std::string& variable,
                            const std::map<std::string, double>& constants,
                            const std::vector<std::string>& extra);

  // A piecewise-linear function of `variable` (PiecewiseLinear::Outside::kExtend).
  static Expression Table(PiecewiseLinear table, const std::string& text,
                          const std::string& variable);

  // A function given as code instead of text (the Python API's callables g1(s), g2(dv)):
  // `text` describes it in outputs. Evaluation calls `f`; what it throws propagates.
  static Expression FromFunction(std::function<double(double)> f, const std::string& text,
                                 const std::string& variable);

  // The same with its exact derivative `derivative` (ExactDerivative).
  static Expression FromFunction(std::function<double(double)> f, const std::string& text,
                                 const std::string& variable,
                                 std::function<double(double)> derivative);

  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

  // Value at x. Only for a function of its own variable alone (OwnVariableOnly()); the others
  // are read through At(). May be non-finite (e.g. 1/s at s = 0): callers decide.
  double operator()(double x) const;
  // Value at a point: the own variable and whichever others the expression reads.
  double At(const AttackPoint& p) const;

  // The exact partial derivative in `name` (s, dv, v, tau, vl, al) of a muParser expression:
  // derived symbolically on first use (attack/expression_derivative.h) and kept, a compiled
  // expression of the same variables (it has partials of its own). Null when there is none: a
  // table (its slopes are exact, table()), a function given as code, another name, or a text
  // outside the symbolic translation (DifferentiateText's rule); callers then differentiate
  // numerically (docs/synthesis.md "Exact derivatives").
  const Expression* Partial(const std::string& name) const;
  // A function of its own variable alone: its exact derivative at x (FromFunction's
  // `derivative`, else Partial(variable())); nullopt when it has none. May be non-finite.
  std::optional<double> ExactDerivative(double x) const;

  // Whether it reads `name` (s, dv, v or tau); its own variable always counts.
  bool Uses(const std::string& name) const;
  bool OwnVariableOnly() const;
  // Whether it is a function given as code (FromFunction): its values are known only by
  // calling it.
  bool IsCode() const;
  // The table of a tabulated function, else null.
  const PiecewiseLinear* table() const;

  const std::string& text() const;
  const std::string& variable() const;

 private:
  struct Impl;
  explicit Expression(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The value of an AttackPoint's variable named s, dv, v, tau, vl or al.
double PointValue(const AttackPoint& p, const std::string& name);
// `p` with that variable set to x.
AttackPoint WithValue(AttackPoint p, const std::string& name, double x);

}  // namespace accattack
