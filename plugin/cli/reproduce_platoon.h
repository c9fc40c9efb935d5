#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/experiment.h"

namespace accattack::cli {

// One run of the platoon section: the experiment and attack file it was loaded from, and the
// loaded experiment.
struct PlatoonRun {
  std::string law;         // the experiment's controller models, "PATH"
  std::string experiment;  // the experiment file's name
  std::string case_name; // the attack file's stem ("none" without one)
  std::string attack;    // what the attack file does ("-" without one)
  Experiment exp;
};

// What `reproduce`'s platoon section runs (issue 32, docs/platoon.md), loaded before any run
// from a scenario's sine/ folder: every sine/experiment_*.xml (a controller each) without an
// attack and under every sine/jam/*.xml, and sine/detect.xml under every sine/messages/*.xml
// (baseline first). Empty (no runs) when the scenario has no sine/ folder.
struct PlatoonPlan {
  std::vector<PlatoonRun> sine;      // per controller, no attack
  std::vector<PlatoonRun> jam;       // per controller and jamming window
  std::vector<PlatoonRun> messages;  // per message attack, with the detectors
  std::vector<std::filesystem::path> inputs;  // every file read (for the output-folder rules)
  bool empty() const { return sine.empty() && messages.empty(); }
};

// Throws InvalidInput (file:line from the loader, or the folder and what it lacks) on bad input.
PlatoonPlan LoadPlatoonPlan(const std::filesystem::path& scenario);

// Runs the plan on embedded SUMO in memory (no folders) and returns report.md's platoon
// section: the sinusoidal-leader table (string stability measured), the jamming benchmark and
// the message-attack catalogue. Prints a line per run on stdout. "" for an empty plan.
std::string RunPlatoonSection(const PlatoonPlan& plan, const std::string& command_line);

}  // namespace accattack::cli
