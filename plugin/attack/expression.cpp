#include "attack/expression.h"

#include <optional>

#include "util/error.h"
#include "util/formula.h"

namespace accattack {

// A one-variable view of util/formula.h (the project's single muParser wrapper).
struct Expression::Impl {
  std::string text;
  std::string variable;
  std::optional<Formula> formula;    // Compile
  std::function<double(double)> fn;  // FromFunction: evaluated instead of a formula
};

Expression Expression::Compile(const std::string& text, const std::string& variable,
                               const std::map<std::string, double>& constants) {
  auto impl = std::make_unique<Impl>();
  impl->formula.emplace(Formula::Compile(text, {variable}, constants));
  impl->text = text;
  impl->variable = variable;
  return Expression(std::move(impl));
}

Expression Expression::FromFunction(std::function<double(double)> f, const std::string& text,
                                    const std::string& variable) {
  if (!f) throw InvalidInput("expression '" + text + "': no function given");
  auto impl = std::make_unique<Impl>();
  impl->text = text;
  impl->variable = variable;
  impl->fn = std::move(f);
  return Expression(std::move(impl));
}

Expression::Expression(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;
Expression::~Expression() = default;

double Expression::operator()(double x) const {
  if (impl_->fn) return impl_->fn(x);
  const double values[1] = {x};
  return (*impl_->formula)(values);
}

const std::string& Expression::text() const { return impl_->text; }
const std::string& Expression::variable() const { return impl_->variable; }

}  // namespace accattack
