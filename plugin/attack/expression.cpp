#include "attack/expression.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cctype>
#include <optional>
#include <set>
#include <span>

#include "attack/expression_derivative.h"
#include "util/error.h"
#include "util/formula.h"

namespace accattack {

// A view of util/formula.h (the project's single muParser wrapper), a table or a callable.
struct Expression::Impl {
  std::string text;
  std::string variable;
  std::optional<Formula> formula;      // Compile
  std::vector<std::string> variables;  // the formula's, own variable first
  std::vector<int> slots;              // each one's index in an AttackPoint (s, dv, v, tau)
  std::optional<PiecewiseLinear> table;  // Table
  std::function<double(double)> fn;      // FromFunction: evaluated instead of a formula
  std::function<double(double)> dfn;     // FromFunction: its exact derivative, when given
  std::map<std::string, double> constants;  // Compile: for the derivatives' formulas
  unsigned used = 0;                     // bit k: reads the AttackPoint field of slot k
  // Exact partials per slot (Partial), prepared on first use: null when there is none.
  mutable std::array<std::unique_ptr<Expression>, 6> partial;
  mutable std::array<bool, 6> prepared{};
};

namespace {

// Identifiers in a muParser text (letters, digits, '_'; not starting with a digit).
std::set<std::string> Identifiers(const std::string& text) {
  std::set<std::string> out;
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (std::isalpha(c) || c == '_') {
      size_t j = i;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
      out.insert(text.substr(i, j - i));
      i = j;
    } else if (std::isdigit(c) || c == '.') {
      i = NumberEnd(text, i);  // a number, with an exponent such as 1e-3
    } else {
      ++i;
    }
  }
  return out;
}

// An AttackPoint's field for s, dv, v, tau; -1 for another variable (e.g. a profile's t).
int SlotOf(const std::string& name) {
  if (name == "s") return 0;
  if (name == "dv") return 1;
  if (name == "v") return 2;
  if (name == "tau") return 3;
  if (name == "vl") return 4;
  if (name == "al") return 5;
  return -1;
}

double SlotValue(const AttackPoint& p, int slot) {
  switch (slot) {
    case 0: return p.s;
    case 1: return p.dv;
    case 2: return p.v;
    case 3: return p.tau;
    case 4: return p.vl;
    case 5: return p.al;
    default: throw SimulationError("internal: an attack point has no such variable");
  }
}

}  // namespace

Expression Expression::Compile(const std::string& text, const std::string& variable,
                               const std::map<std::string, double>& constants) {
  return Compile(text, variable, constants, {});
}

Expression Expression::Compile(const std::string& text, const std::string& variable,
                               const std::map<std::string, double>& constants,
                               const std::vector<std::string>& extra) {
  auto impl = std::make_unique<Impl>();
  impl->variables = {variable};
  const std::set<std::string> ids = Identifiers(text);
  for (const auto& name : extra) {
    if (name != variable && ids.count(name)) impl->variables.push_back(name);
  }
  impl->formula.emplace(Formula::Compile(text, impl->variables, constants));
  for (const auto& name : impl->variables) impl->slots.push_back(SlotOf(name));
  impl->text = text;
  impl->variable = variable;
  impl->constants = constants;
  return Expression(std::move(impl));
}

Expression Expression::Table(PiecewiseLinear table, const std::string& text,
                             const std::string& variable) {
  auto impl = std::make_unique<Impl>();
  impl->text = text;
  impl->variable = variable;
  impl->variables = {variable};
  impl->slots = {SlotOf(variable)};
  impl->table.emplace(std::move(table));
  return Expression(std::move(impl));
}

Expression Expression::FromFunction(std::function<double(double)> f, const std::string& text,
                                    const std::string& variable) {
  if (!f) throw InvalidInput("expression '" + text + "': no function given");
  auto impl = std::make_unique<Impl>();
  impl->text = text;
  impl->variable = variable;
  impl->variables = {variable};
  impl->slots = {SlotOf(variable)};
  impl->fn = std::move(f);
  return Expression(std::move(impl));
}

Expression Expression::FromFunction(std::function<double(double)> f, const std::string& text,
                                    const std::string& variable,
                                    std::function<double(double)> derivative) {
  Expression e = FromFunction(std::move(f), text, variable);
  e.impl_->dfn = std::move(derivative);
  return e;
}

Expression::Expression(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {
  for (int slot : impl_->slots) {
    if (slot >= 0) impl_->used |= 1u << slot;
  }
}
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;
Expression::~Expression() = default;

double Expression::operator()(double x) const {
  if (impl_->fn) return impl_->fn(x);
  if (impl_->table) return (*impl_->table)(x);
  if (impl_->variables.size() != 1) {
    throw SimulationError("internal: expression '" + impl_->text +
                          "' reads several variables and was evaluated at one");
  }
  const double values[1] = {x};
  return (*impl_->formula)(values);
}

double Expression::At(const AttackPoint& p) const {
  if (impl_->fn || impl_->table || impl_->variables.size() == 1) {
    return (*this)(SlotValue(p, impl_->slots.front()));
  }
  double values[4];
  const size_t n = impl_->variables.size();
  for (size_t i = 0; i < n; ++i) values[i] = SlotValue(p, impl_->slots[i]);
  return (*impl_->formula)(std::span<const double>(values, n));
}

const Expression* Expression::Partial(const std::string& name) const {
  const int slot = SlotOf(name);
  if (slot < 0 || !impl_->formula) return nullptr;
  if (!impl_->prepared[slot]) {
    impl_->prepared[slot] = true;
    const std::optional<SymbolicDerivative> d =
        DifferentiateText(impl_->text, name, impl_->variables, impl_->constants);
    if (d) {
      try {
        impl_->partial[slot] = std::make_unique<Expression>(
            Compile(d->text, impl_->variable, d->constants, impl_->variables));
      } catch (const std::exception&) {
        impl_->partial[slot].reset();  // not muParser's: the numeric derivative stays
      }
    }
  }
  return impl_->partial[slot].get();
}

std::optional<double> Expression::ExactDerivative(double x) const {
  if (impl_->dfn) return impl_->dfn(x);
  if (impl_->fn || impl_->table || impl_->variables.size() != 1) return std::nullopt;
  const Expression* d = Partial(impl_->variable);
  if (d == nullptr) return std::nullopt;
  return (*d)(x);
}

bool Expression::Uses(const std::string& name) const {
  const int slot = SlotOf(name);
  if (slot >= 0) return (impl_->used >> slot) & 1u;
  return std::find(impl_->variables.begin(), impl_->variables.end(), name) != impl_->variables.end();
}

bool Expression::OwnVariableOnly() const { return impl_->variables.size() == 1; }

bool Expression::IsCode() const { return static_cast<bool>(impl_->fn); }

const PiecewiseLinear* Expression::table() const {
  return impl_->table ? &*impl_->table : nullptr;
}

const std::string& Expression::text() const { return impl_->text; }
const std::string& Expression::variable() const { return impl_->variable; }

double PointValue(const AttackPoint& p, const std::string& name) {
  if (SlotOf(name) < 0) throw SimulationError("internal: no attack variable '" + name + "'");
  return SlotValue(p, SlotOf(name));
}

AttackPoint WithValue(AttackPoint p, const std::string& name, double x) {
  if (name == "s") {
    p.s = x;
  } else if (name == "dv") {
    p.dv = x;
  } else if (name == "v") {
    p.v = x;
  } else if (name == "tau") {
    p.tau = x;
  } else if (name == "vl") {
    p.vl = x;
  } else if (name == "al") {
    p.al = x;
  } else {
    throw SimulationError("internal: no attack variable '" + name + "'");
  }
  return p;
}

}  // namespace accattack
