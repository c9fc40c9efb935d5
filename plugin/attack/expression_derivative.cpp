#include "attack/expression_derivative.h"

#include <ginac/ginac.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "util/formula.h"

namespace accattack {

namespace {

// muParser's functions GiNaC has under the same name and meaning; ln is GiNaC's log.
const std::set<std::string>& SmoothFunctions() {
  static const std::set<std::string> names = {"sin",  "cos",  "tan",   "asin",  "acos",
                                              "atan", "sinh", "cosh",  "tanh",  "asinh",
                                              "acosh", "atanh", "exp", "sqrt", "abs"};
  return names;
}

bool Fail(std::string* why, const std::string& reason) {
  if (why != nullptr) *why = reason;
  return false;
}

// The text in GiNaC's syntax: decimal literals as named constants (`literals`), _pi as Pi,
// _e as exp(1), ln as log. False (and why) for what the translation does not cover.
bool Translate(const std::string& text, const std::set<std::string>& names, std::string& out,
               std::map<std::string, double>& literals, std::string* why) {
  std::string compact;
  for (char c : text) {
    if (!std::isspace(static_cast<unsigned char>(c))) compact += c;
  }
  if (compact.find("^-") != std::string::npos || compact.find("^+") != std::string::npos) {
    return Fail(why, "a signed power (a^-b)");
  }
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (std::isspace(c)) {
      ++i;
    } else if (std::isalpha(c) || c == '_') {
      size_t j = i;
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
      const std::string id = text.substr(i, j - i);
      if (id == "_pi") {
        out += "Pi";
      } else if (id == "_e") {
        out += "exp(1)";
      } else if (id == "ln") {
        out += "log";
      } else if (id == "Pi" || id == "I" || id == "Euler" || id == "Catalan") {
        return Fail(why, "the identifier '" + id + "' (a GiNaC constant)");
      } else if (names.count(id) || SmoothFunctions().count(id)) {
        out += id;
      } else {
        return Fail(why, "the function or name '" + id + "'");
      }
      i = j;
    } else if (std::isdigit(c) || c == '.') {
      const size_t j = NumberEnd(text, i);
      const std::string lit = text.substr(i, j - i);
      const bool small_integer = lit.find_first_not_of("0123456789") == std::string::npos && lit.size() <= 9;
      if (small_integer) {
        out += lit;  // exact in both
      } else {
        std::string name = "acclit" + std::to_string(literals.size());
        while (names.count(name)) name += "x";
        literals[name] = std::strtod(lit.c_str(), nullptr);
        out += name;
      }
      i = j;
    } else if (std::string("+-*/^(),").find(static_cast<char>(c)) != std::string::npos) {
      out += static_cast<char>(c);
      ++i;
    } else {
      return Fail(why, std::string("the operator '") + static_cast<char>(c) + "' (piecewise or logical)");
    }
  }
  return true;
}

// muParser text of a GiNaC expression, every operation in parentheses. False for what muParser
// has no name for (e.g. csgn, a complex number).
bool Print(const GiNaC::ex& e, std::string& out) {
  using namespace GiNaC;
  if (is_a<numeric>(e)) {
    const numeric n = ex_to<numeric>(e);
    if (!n.is_real()) return false;
    if (n.is_integer() || n.is_rational()) {
      std::ostringstream ss;
      if (n.is_integer()) {
        ss << "(" << n << ")";
      } else {
        ss << "(" << n.numer() << "/" << n.denom() << ")";
      }
      out += ss.str();
      return true;
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, "(%.17g)", n.to_double());
    out += buf;
    return true;
  }
  if (is_a<symbol>(e)) {
    out += ex_to<symbol>(e).get_name();
    return true;
  }
  if (is_a<constant>(e)) {
    if (e.is_equal(Pi)) {
      out += "_pi";
      return true;
    }
    return false;
  }
  if (is_a<add>(e) || is_a<mul>(e)) {
    const char* op = is_a<add>(e) ? "+" : "*";
    out += "(";
    for (size_t k = 0; k < e.nops(); ++k) {
      if (k > 0) out += op;
      if (!Print(e.op(k), out)) return false;
    }
    out += ")";
    return true;
  }
  if (is_a<power>(e)) {
    out += "(";
    if (!Print(e.op(0), out)) return false;
    out += "^";
    if (!Print(e.op(1), out)) return false;
    out += ")";
    return true;
  }
  if (is_a<function>(e)) {
    std::string name = ex_to<function>(e).get_name();
    if (name == "log") name = "ln";
    if (name != "ln" && (!SmoothFunctions().count(name) || name == "sqrt")) return false;
    out += name + "(";
    for (size_t k = 0; k < e.nops(); ++k) {
      if (k > 0) out += ",";
      if (!Print(e.op(k), out)) return false;
    }
    out += ")";
    return true;
  }
  return false;
}

// GiNaC's value of e at the probe values (NaN when not a real number).
double GinacValue(const GiNaC::ex& e, const GiNaC::lst& at) {
  try {
    const GiNaC::ex v = e.subs(at).evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(v)) return std::nan("");
    const GiNaC::numeric n = GiNaC::ex_to<GiNaC::numeric>(v);
    return n.is_real() ? n.to_double() : std::nan("");
  } catch (...) {
    return std::nan("");
  }
}

// Does GiNaC read the text as muParser does? Both evaluated at two probe points.
bool SameReading(const std::string& text, const GiNaC::ex& parsed, const std::vector<std::string>& identifiers,
                 const std::map<std::string, double>& constants, const std::map<std::string, GiNaC::realsymbol>& syms,
                 const std::map<std::string, double>& literals) {
  const Formula f = Formula::Compile(text, identifiers, constants);
  bool compared = false;
  for (int probe = 0; probe < 2; ++probe) {
    std::vector<double> values;
    GiNaC::lst at;
    for (size_t k = 0; k < identifiers.size(); ++k) {
      const double x = probe == 0 ? 1.3 + 0.37 * static_cast<double>(k) : 2.9 - 0.21 * static_cast<double>(k);
      values.push_back(x);
      at.append(syms.at(identifiers[k]) == x);
    }
    for (const auto& [name, value] : constants) at.append(syms.at(name) == value);
    for (const auto& [name, value] : literals) at.append(syms.at(name) == value);
    const double a = f(values);
    const double b = GinacValue(parsed, at);
    if (std::isfinite(a) != std::isfinite(b)) return false;
    if (!std::isfinite(a)) continue;
    if (std::abs(a - b) > 1e-9 * std::max(1.0, std::abs(a))) return false;
    compared = true;
  }
  return compared;
}

}  // namespace

std::optional<SymbolicDerivative> DifferentiateText(const std::string& text,
                                                    const std::string& variable,
                                                    const std::vector<std::string>& identifiers,
                                                    const std::map<std::string, double>& constants,
                                                    std::string* why) {
  std::set<std::string> names(identifiers.begin(), identifiers.end());
  for (const auto& [name, value] : constants) names.insert(name);
  std::string translated;
  std::map<std::string, double> literals;
  if (!Translate(text, names, translated, literals, why)) return std::nullopt;
  std::map<std::string, GiNaC::realsymbol> syms;
  GiNaC::symtab table;
  for (const std::string& name : names) syms.emplace(name, GiNaC::realsymbol(name));
  for (const auto& [name, value] : literals) syms.emplace(name, GiNaC::realsymbol(name));
  for (const auto& [name, sym] : syms) table[name] = sym;
  if (!syms.count(variable)) return std::nullopt;
  try {
    GiNaC::parser reader(table, true);
    const GiNaC::ex parsed = reader(translated);
    if (!SameReading(text, parsed, identifiers, constants, syms, literals)) {
      Fail(why, "GiNaC reads '" + text + "' differently from muParser");
      return std::nullopt;
    }
    SymbolicDerivative out;
    if (!Print(parsed.diff(syms.at(variable)), out.text)) {
      Fail(why, "the derivative has a function muParser does not name");
      return std::nullopt;
    }
    out.constants = constants;
    for (const auto& [name, value] : literals) out.constants[name] = value;
    return out;
  } catch (const std::exception& e) {
    Fail(why, std::string("GiNaC: ") + e.what());
    return std::nullopt;
  }
}

}  // namespace accattack
