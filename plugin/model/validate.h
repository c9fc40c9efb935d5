#pragma once

#include <string_view>

namespace accattack {

// Helpers for params Validate(): throw InvalidInput "<what>: <field> = <value>, expected ...".
void RequirePositive(std::string_view what, std::string_view field, double value);
void RequireNonNegative(std::string_view what, std::string_view field, double value);
void RequireNegative(std::string_view what, std::string_view field, double value);
void RequireFinite(std::string_view what, std::string_view field, double value);
void RequireInRange(std::string_view what, std::string_view field, double value, double lo,
                    double hi, bool upper_open = false);

}  // namespace accattack
