#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace accattack {

// The exact partial derivative of a muParser expression, prepared once (issue 33: the attack
// functions' derivatives were central differences evaluated every step). GiNaC parses the text,
// differentiates it symbolically and the result is printed back as muParser text, fully
// parenthesised, for the same evaluator (util/formula.h). Decimal literals become named
// constants holding the double muParser reads, so the derivative uses the same numbers.
struct SymbolicDerivative {
  std::string text;                         // muParser text of d text / d variable
  std::map<std::string, double> constants;  // the given constants and the literals' names
};

// d text / d `variable`, where `identifiers` are the variables the text may read and
// `constants` its named constants (study parameters). nullopt, with the reason in `why`, when
// the text uses what this translation does not cover, and the caller keeps its numeric
// derivative (docs/synthesis.md "Exact derivatives"): a comparison, logical or conditional
// operator (<, >, ==, &&, ?:, ...: piecewise), a function outside sin cos tan asin acos atan
// sinh cosh tanh asinh acosh atanh exp sqrt abs ln (log, log2, log10, min, max, sum, avg, sign,
// rint), a chained or signed power (a^b^c, a^-b: muParser and GiNaC group them differently), an
// identifier GiNaC reserves (Pi, I, Euler, Catalan), a text GiNaC cannot parse, or one whose
// GiNaC reading differs from muParser's value at two probe points.
std::optional<SymbolicDerivative> DifferentiateText(const std::string& text,
                                                    const std::string& variable,
                                                    const std::vector<std::string>& identifiers,
                                                    const std::map<std::string, double>& constants,
                                                    std::string* why = nullptr);

}  // namespace accattack
