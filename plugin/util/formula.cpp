#include "util/formula.h"

#include <muParser.h>

#include <algorithm>
#include <cassert>

#include "util/error.h"

namespace accattack {

struct Formula::Impl {
  std::string text;
  std::vector<std::string> variables;
  std::unique_ptr<double[]> storage;  // one slot per variable; muParser holds the addresses
  std::vector<std::string> used;      // variables the expression mentions
  mu::Parser parser;
};

namespace {
// Collects every identifier muParser did not know, so unknown names can be reported by name.
double* CollectUnknown(const char* name, void* user_data) {
  auto* unknown = static_cast<std::map<std::string, double>*>(user_data);
  return &(*unknown)[name];
}

std::string Allowed(const std::vector<std::string>& variables,
                    const std::map<std::string, double>& constants) {
  std::string allowed;
  for (const auto& v : variables) allowed += (allowed.empty() ? "" : ", ") + v;
  for (const auto& [name, value] : constants) allowed += (allowed.empty() ? "" : ", ") + name;
  return allowed;
}

}  // namespace

Formula Formula::Compile(const std::string& text, const std::vector<std::string>& variables,
                         const std::map<std::string, double>& constants) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InvalidInput("empty expression");
  }
  auto impl = std::make_unique<Impl>();
  impl->text = text;
  impl->variables = variables;
  impl->storage = std::make_unique<double[]>(std::max<std::size_t>(1, variables.size()));
  std::map<std::string, double> unknown;
  try {
    for (std::size_t i = 0; i < variables.size(); ++i) {
      impl->parser.DefineVar(variables[i], &impl->storage[i]);
    }
    for (const auto& [name, value] : constants) {
      if (std::find(variables.begin(), variables.end(), name) != variables.end()) {
        throw InvalidInput("parameter '" + name + "' has the name of the variable of '" + text +
                           "'");
      }
      impl->parser.DefineConst(name, value);
    }
    impl->parser.SetVarFactory(CollectUnknown, &unknown);
    impl->parser.SetExpr(text);
    impl->parser.Eval();  // forces the parse; the value at 0 may be non-finite, that is fine
    for (const auto& [name, ptr] : impl->parser.GetUsedVar()) impl->used.push_back(name);
  } catch (const mu::Parser::exception_type& e) {
    throw InvalidInput("cannot parse expression '" + text + "': " + e.GetMsg());
  }
  if (!unknown.empty()) {
    throw InvalidInput("unknown variable '" + unknown.begin()->first + "' in expression '" + text +
                       "' (allowed: " + Allowed(variables, constants) + ")");
  }
  return Formula(std::move(impl));
}

Formula::Formula(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Formula::Formula(Formula&&) noexcept = default;
Formula& Formula::operator=(Formula&&) noexcept = default;
Formula::~Formula() = default;

double Formula::operator()(std::span<const double> values) const {
  assert(values.size() == impl_->variables.size());
  std::copy(values.begin(), values.end(), impl_->storage.get());
  return impl_->parser.Eval();
}

bool Formula::Uses(const std::string& variable) const {
  return std::find(impl_->used.begin(), impl_->used.end(), variable) != impl_->used.end();
}

const std::string& Formula::text() const { return impl_->text; }
const std::vector<std::string>& Formula::variables() const { return impl_->variables; }

}  // namespace accattack
