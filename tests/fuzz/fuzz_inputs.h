#pragma once

// The three fuzzed entry points (issue 8), shared by the libFuzzer targets and by
// regression_test.cpp, which replays saved inputs through the same code.
//
// Each Run*Input returns normally when the input is accepted or cleanly rejected
// (accattack::InvalidInput, SimulationError). Anything else escapes: a crash, a sanitizer
// report, std::bad_alloc, another exception type, or a hang (libFuzzer's -timeout) is a finding.
// What a loader accepted is also written as JSON, as summary.json and check --json write it:
// text that is not UTF-8 escapes there as nlohmann's type_error.316 (issue 19).
//
// Inputs may name the paper scenario through the placeholder @PAPER@ (the absolute path of
// scenarios/paper), so saved inputs do not depend on where the repository is checked out.

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "attack/activation.h"
#include "attack/expression.h"
#include "io/attack_loader.h"
#include "io/experiment.h"
#include "util/error.h"

namespace accattack::fuzz {

// Named parameters the scenarios' expressions use (scenarios/paper/study_linear_attacks.xml).
inline const std::map<std::string, double>& Constants() {
  static const std::map<std::string, double> kConstants{{"r1", -0.5}, {"r2", 0.25}};
  return kConstants;
}

inline std::string ExpandPlaceholders(std::string text) {
  static const std::string kKey = "@PAPER@";
  const std::string paper = (std::filesystem::path(ACC_ATTACK_SOURCE_DIR) / "scenarios" / "paper")
                                .lexically_normal()
                                .string();
  for (size_t at = text.find(kKey); at != std::string::npos; at = text.find(kKey, at)) {
    text.replace(at, kKey.size(), paper);
    at += paper.size();
  }
  return text;
}

// The input as a file in a per-process folder (the loaders read files; relative paths in the
// input resolve against this folder).
inline std::filesystem::path WriteInput(std::string_view name, const uint8_t* data, size_t size) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("acc-attack-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path file = dir / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  const std::string text = ExpandPlaceholders(std::string(reinterpret_cast<const char*>(data), size));
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  return file;
}

// Drives every loaded attack over a short run, as the engines do: fixed and periodic schedules
// through Falsify, random and triggered ones through AttackActivation, 0..200 s at 0.1 s.
inline void ExerciseAttacks(const AttackSet& set) {
  const Observation truth{25.0, -1.0, 20.0, true};
  for (const auto& attack : set.attacks) {
    AttackActivation activation(*attack, "v2", 0.0);
    for (int i = 0; i <= 2000; ++i) {
      const double t = 0.1 * i;
      const Observation seen = attack->Falsify(t, truth);
      (void)seen;
      if (activation.Update(t, i < 1000 ? "e0" : "e1", truth)) (void)attack->Apply(truth);
    }
  }
}

// The texts of the loaded attacks as JSON (throws nlohmann::json::type_error for non-UTF-8).
inline void DumpAttackTexts(const AttackSet& set) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& a : set.attacks) {
    j.push_back({{"id", a->id()},
                 {"g1", a->g1() ? a->g1()->text() : ""},
                 {"g2", a->g2() ? a->g2()->text() : ""},
                 {"vehicles", a->vehicles()},
                 {"vtype", std::holds_alternative<VTypeTargets>(a->targets())
                               ? std::get<VTypeTargets>(a->targets()).vtype
                               : std::string()},
                 {"trigger_edge", std::holds_alternative<TriggeredSchedule>(a->schedule())
                                      ? std::get<TriggeredSchedule>(a->schedule()).edge.value_or("")
                                      : std::string()}});
  }
  (void)j.dump();
}

// The texts of a loaded experiment as JSON: ids of controllers, detectors, named vehicles and
// vTypes, profile expressions, and its attacks.
inline void DumpExperimentTexts(const Experiment& exp) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& [id, c] : exp.controllers) j.push_back(id);
  for (const auto& d : exp.detectors) j.push_back(d.id);
  for (const auto& m : exp.mentions) j.push_back(m.vehicle);
  for (const auto& m : exp.vtypes_named) j.push_back(m.vehicle);
  for (const auto& p : exp.profiles) j.push_back(p.speed->text());
  (void)j.dump();
  DumpAttackTexts(exp.attacks);
}

inline void RunAttacksInput(const uint8_t* data, size_t size) {
  const auto file = WriteInput("attacks.xml", data, size);
  try {
    const AttackSet set = LoadAttacks(file, Constants());
    DumpAttackTexts(set);
    ExerciseAttacks(set);
  } catch (const InvalidInput&) {
  } catch (const SimulationError&) {
  }
}

inline void RunExperimentInput(const uint8_t* data, size_t size) {
  const auto file = WriteInput("experiment.xml", data, size);
  try {
    const Experiment exp = LoadExperiment(file, std::nullopt, Constants());
    DumpExperimentTexts(exp);
    for (const auto& profile : exp.profiles) {
      for (double t : {0.0, 50.0, 200.0}) (void)(*profile.speed)(t);
    }
    ExerciseAttacks(exp.attacks);
  } catch (const InvalidInput&) {
  } catch (const SimulationError&) {
  }
}

// Input "<variable>:<expression>" with variable s, dv or t; otherwise the whole input is an
// expression in s. Compiled with the study constants r1, r2 and evaluated at a few points.
inline void RunExpressionInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::string variable = "s";
  for (const char* v : {"s:", "dv:", "t:"}) {
    if (text.rfind(v, 0) == 0) {
      variable = std::string(v, std::char_traits<char>::length(v) - 1);
      text.erase(0, variable.size() + 1);
      break;
    }
  }
  try {
    const Expression e = Expression::Compile(text, variable, Constants());
    constexpr double kInf = std::numeric_limits<double>::infinity();
    constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
    for (double x : {0.0, 1.0, -1.0, 0.5, 21.0, -1e-3, 1e6, -1e300, kInf, kNan}) (void)e(x);
  } catch (const InvalidInput&) {
  } catch (const SimulationError&) {
  }
}

}  // namespace accattack::fuzz
