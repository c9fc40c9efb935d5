#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace accattack {

// A scalar function of one variable written as a muParser expression, e.g. "0.4*sin(s) - 0.5*s".
// Named constants (study parameters such as r1) may be supplied at compile time; any other
// identifier is rejected. Movable, not copyable; not thread-safe (one per thread).
class Expression {
 public:
  // Throws InvalidInput: "cannot parse expression '<text>': <reason> at position N",
  // "unknown variable 'x' in expression '<text>' (allowed: s)", and for what muParser accepts
  // but is no function of one variable: an assignment (s=5) and a comma list (1,2).
  static Expression Compile(const std::string& text, const std::string& variable,
                            const std::map<std::string, double>& constants = {});

  // A function given as code instead of text (the Python API's callables g1(s), g2(dv)):
  // `text` describes it in outputs. Evaluation calls `f`; what it throws propagates.
  static Expression FromFunction(std::function<double(double)> f, const std::string& text,
                                 const std::string& variable);

  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

  // Value at x. May be non-finite (e.g. 1/s at s = 0); callers decide what that means.
  double operator()(double x) const;

  const std::string& text() const;
  const std::string& variable() const;

 private:
  struct Impl;
  explicit Expression(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace accattack
