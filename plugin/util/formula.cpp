#include "util/formula.h"

#include <muParser.h>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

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

// An expression as messages quote it: whole up to 80 bytes, else its start and its length
// (an 800 KB expression is not echoed).
std::string Shown(const std::string& text) {
  constexpr size_t kShown = 80;
  if (text.size() <= kShown) return "'" + text + "'";
  size_t cut = kShown;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // UTF-8 boundary
  return "'" + text.substr(0, cut) + "...' (" + std::to_string(text.size()) + " characters)";
}

// A number literal beyond a double ("1e400"), which muParser would take for a variable name:
// refused by name. Identifiers (x1e400) are skipped whole.
void RequireRepresentableNumbers(const std::string& text) {
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (std::isalpha(c) || c == '_') {
      while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) ++i;
      continue;
    }
    if (!std::isdigit(c) && c != '.') {
      ++i;
      continue;
    }
    errno = 0;
    char* end = nullptr;
    const double x = std::strtod(text.c_str() + i, &end);
    const size_t used = static_cast<size_t>(end - (text.c_str() + i));
    if (used == 0) {
      ++i;
      continue;
    }
    if (errno == ERANGE && std::isinf(x)) {
      throw InvalidInput("number " + text.substr(i, used) + " in expression " + Shown(text) +
                         " is beyond the range of a double (largest about 1.8e308)");
    }
    i += used;
  }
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
  if (const size_t at = FindAssignment(text); at != std::string::npos) {
    throw InvalidInput("expression " + Shown(text) + " assigns with '=' at position " +
                       std::to_string(at) + ": an attack or speed function only computes a value "
                       "(compare with ==)");
  }
  RequireRepresentableNumbers(text);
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
        throw InvalidInput("parameter '" + name + "' has the name of the variable of " + Shown(text));
      }
      impl->parser.DefineConst(name, value);
    }
    impl->parser.SetVarFactory(CollectUnknown, &unknown);
    impl->parser.SetExpr(text);
    impl->parser.Eval();  // forces the parse; the value at 0 may be non-finite, that is fine
    for (const auto& [name, ptr] : impl->parser.GetUsedVar()) impl->used.push_back(name);
  } catch (const mu::Parser::exception_type& e) {
    throw InvalidInput("cannot parse expression " + Shown(text) + ": " + e.GetMsg());
  }
  if (const int n = impl->parser.GetNumResults(); n != 1) {
    throw InvalidInput("expression " + Shown(text) + " is a list of " + std::to_string(n) +
                       " values separated by commas, expected one value (commas separate only "
                       "the arguments of a function such as min(s, 5))");
  }
  if (!unknown.empty()) {
    throw InvalidInput("unknown variable '" + unknown.begin()->first + "' in expression " + Shown(text) +
                       " (allowed: " + Allowed(variables, constants) + ")");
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

size_t NumberEnd(const std::string& text, size_t i) {
  const auto digit = [&text](size_t k) { return k < text.size() && std::isdigit(static_cast<unsigned char>(text[k])); };
  size_t j = i;
  while (digit(j) || (j < text.size() && text[j] == '.')) ++j;
  if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
    size_t k = j + 1;
    if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
    if (digit(k)) {
      j = k;
      while (digit(j)) ++j;
    }
  }
  return j;
}

}  // namespace accattack
