#include "attack/expression.h"

#include <muParser.h>

#include <set>

#include "util/error.h"

namespace accattack {

struct Expression::Impl {
  std::string text;
  std::string variable;
  mutable double x = 0.0;  // the variable's storage; muParser holds its address
  mu::Parser parser;
  std::function<double(double)> fn;  // FromFunction: evaluated instead of the parser
};

namespace {
// Collects every identifier muParser did not know, so unknown names can be reported by name.
double* CollectUnknown(const char* name, void* user_data) {
  auto* unknown = static_cast<std::map<std::string, double>*>(user_data);
  return &(*unknown)[name];
}
// Position of an assignment '=' (muParser's s=5 assigns to the variable and yields 5), or npos.
// '=' belongs to a comparison in ==, <=, >= and !=.
size_t FindAssignment(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '=') continue;
    const char before = i > 0 ? text[i - 1] : ' ';
    const char after = i + 1 < text.size() ? text[i + 1] : ' ';
    if (after == '=') {
      ++i;  // "==": skip both
      continue;
    }
    if (before != '<' && before != '>' && before != '!') return i;
  }
  return std::string::npos;
}
}  // namespace

Expression Expression::Compile(const std::string& text, const std::string& variable,
                               const std::map<std::string, double>& constants) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InvalidInput("empty expression");
  }
  if (const size_t at = FindAssignment(text); at != std::string::npos) {
    throw InvalidInput("expression '" + text + "' assigns with '=' at position " +
                       std::to_string(at) + ": an attack or speed function only computes a value "
                       "(compare with ==)");
  }
  auto impl = std::make_unique<Impl>();
  impl->text = text;
  impl->variable = variable;
  std::map<std::string, double> unknown;
  try {
    impl->parser.DefineVar(variable, &impl->x);
    for (const auto& [name, value] : constants) {
      if (name == variable) {
        throw InvalidInput("parameter '" + name + "' has the name of the variable of '" + text +
                           "'");
      }
      impl->parser.DefineConst(name, value);
    }
    impl->parser.SetVarFactory(CollectUnknown, &unknown);
    impl->parser.SetExpr(text);
    impl->parser.Eval();  // forces the parse; evaluation at x = 0 may be non-finite, that is fine
  } catch (const mu::Parser::exception_type& e) {
    throw InvalidInput("cannot parse expression '" + text + "': " + e.GetMsg());
  }
  if (const int n = impl->parser.GetNumResults(); n != 1) {
    throw InvalidInput("expression '" + text + "' is a list of " + std::to_string(n) +
                       " values separated by commas, expected one value (commas separate only "
                       "the arguments of a function such as min(s, 5))");
  }
  if (!unknown.empty()) {
    std::string allowed = variable;
    for (const auto& [name, value] : constants) allowed += ", " + name;
    throw InvalidInput("unknown variable '" + unknown.begin()->first + "' in expression '" + text +
                       "' (allowed: " + allowed + ")");
  }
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
  impl_->x = x;
  return impl_->parser.Eval();
}

const std::string& Expression::text() const { return impl_->text; }
const std::string& Expression::variable() const { return impl_->variable; }

}  // namespace accattack
