#pragma once

#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace accattack {

// A scalar function of named variables written as a muParser expression, e.g.
// "k*(s - 2 - 1.5*v) + 0.3*dv". Named constants (parameters) are fixed at compile time; any
// other identifier is rejected. The one muParser wrapper of the project: attack/expression.h
// (one variable) and the expression car-following law (model/laws/expression_law.h) build on it.
// Movable, not copyable; not thread-safe (one per thread).
class Formula {
 public:
  // Throws InvalidInput: "empty expression", "cannot parse expression '<text>': <reason>",
  // "unknown variable 'x' in expression '<text>' (allowed: s, dv, ...)" or "parameter 'p' has
  // the name of the variable of '<text>'".
  static Formula Compile(const std::string& text, const std::vector<std::string>& variables,
                         const std::map<std::string, double>& constants = {});

  Formula(Formula&&) noexcept;
  Formula& operator=(Formula&&) noexcept;
  ~Formula();

  // Value at the given variable values, in the order of variables(); values.size() must equal
  // variables().size(). May be non-finite; callers decide what that means.
  double operator()(std::span<const double> values) const;

  // Whether the expression text mentions `variable` (as muParser resolved it).
  bool Uses(const std::string& variable) const;

  const std::string& text() const;
  const std::vector<std::string>& variables() const;

 private:
  struct Impl;
  explicit Formula(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The end of the number that starts at text[i] (a digit or '.') in a muParser text: its digits
// and dots, and an exponent such as e-3 when digits follow (1e-3's 'e' is no identifier).
size_t NumberEnd(const std::string& text, size_t i);

}  // namespace accattack
