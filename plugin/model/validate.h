#pragma once

#include <string>
#include <string_view>

namespace accattack {

// The values a parameter may take: an interval with each end open or closed, and its unit.
// Every numeric attribute of acc-attack's own files and the matching command-line options
// has one (docs/experiments.md, docs/detection.md, docs/studies.md list them); values outside
// it are refused rather than run as something else (1e308 steps overflowing into one step).
struct ValueRange {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;  // lo itself excluded
  bool hi_open = false;  // hi itself excluded
  std::string_view unit;  // "s", "m/s", ... ("" for a pure number)

  // Finite and within the interval.
  bool Contains(double x) const;
  // "> 0 and <= 3600 [s]", ">= 0 and <= 1": what a message says was expected.
  std::string Text() const;
};

// Ranges used by several files and options.
// Times [s]: attack windows and schedules, the run's end. 1e9 s is 31.7 years; a run is at
// most 1e9 steps of 0.001 to 10 s besides (kMaxRunSteps), so a time never overflows a step count.
inline constexpr double kMaxTime_s = 1e9;
inline constexpr ValueRange kTimeRange{0.0, kMaxTime_s, false, false, "s"};      // >= 0
inline constexpr ValueRange kDurationRange{0.0, kMaxTime_s, true, false, "s"};   // > 0
inline constexpr ValueRange kSpeedRange{0.0, 100.0, false, false, "m/s"};  // 360 km/h
inline constexpr ValueRange kPositiveSpeedRange{0.0, 100.0, true, false, "m/s"};
inline constexpr ValueRange kAccelRange{0.0, 20.0, true, false, "m/s^2"};  // about 2 g
// Spacings a radar could report and relative speeds two road vehicles could have: the stealth
// check's domain (<attacks spacingMin ...>, --s-range, --dv-range) and attack triggers.
inline constexpr ValueRange kSpacingDomainRange{0.0, 10000.0, false, false, "m"};
inline constexpr ValueRange kRelativeSpeedDomainRange{-100.0, 100.0, false, false, "m/s"};

// Helpers for params Validate(): throw InvalidInput "<what>: <field> = <value>, expected ...".
void RequirePositive(std::string_view what, std::string_view field, double value);
void RequireNonNegative(std::string_view what, std::string_view field, double value);
void RequireNegative(std::string_view what, std::string_view field, double value);
void RequireFinite(std::string_view what, std::string_view field, double value);
void RequireInRange(std::string_view what, std::string_view field, double value, double lo,
                    double hi, bool upper_open = false);
// "<what>: <field> = <value>, expected a finite number <range.Text()>".
void RequireIn(std::string_view what, std::string_view field, double value,
               const ValueRange& range);

}  // namespace accattack
