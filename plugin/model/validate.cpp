#include "model/validate.h"

#include <cmath>
#include <string>

#include "util/error.h"

namespace accattack {
namespace {
[[noreturn]] void Fail(std::string_view what, std::string_view field, double value,
                       const std::string& expected) {
  throw InvalidInput(std::string(what) + ": " + std::string(field) + " = " + FormatNumber(value) +
                     ", expected " + expected);
}
}  // namespace

bool ValueRange::Contains(double x) const {
  return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
}

std::string ValueRange::Text() const {
  std::string t = std::string(lo_open ? "> " : ">= ") + FormatNumber(lo) + " and " +
                  (hi_open ? "< " : "<= ") + FormatNumber(hi);
  if (!unit.empty()) t += " [" + std::string(unit) + "]";
  return t;
}

void RequireIn(std::string_view what, std::string_view field, double value,
               const ValueRange& range) {
  if (!range.Contains(value)) Fail(what, field, value, "a finite number " + range.Text());
}

void RequireFinite(std::string_view what, std::string_view field, double value) {
  if (!std::isfinite(value)) Fail(what, field, value, "a finite number");
}

void RequirePositive(std::string_view what, std::string_view field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) Fail(what, field, value, "a finite number > 0");
}

void RequireNonNegative(std::string_view what, std::string_view field, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) Fail(what, field, value, "a finite number >= 0");
}

void RequireNegative(std::string_view what, std::string_view field, double value) {
  if (!(std::isfinite(value) && value < 0.0)) Fail(what, field, value, "a finite number < 0");
}

void RequireInRange(std::string_view what, std::string_view field, double value, double lo,
                    double hi, bool upper_open) {
  const bool ok = std::isfinite(value) && value >= lo && (upper_open ? value < hi : value <= hi);
  if (!ok) {
    Fail(what, field, value,
         "a value in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + (upper_open ? ")" : "]"));
  }
}

}  // namespace accattack
