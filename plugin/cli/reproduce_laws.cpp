#include "cli/reproduce_laws.h"

#include <algorithm>
#include <iostream>

#include "check/check.h"
#include "cli/reproduce_mitigation.h"
#include "io/experiment.h"

namespace accattack::cli {

namespace fs = std::filesystem;

namespace {

// experiment.xml first, then experiment_law_*.xml by name; none of those: nothing.
std::vector<fs::path> LawExperiments(const fs::path& scenario) {
  std::vector<fs::path> laws;
  for (const auto& e : fs::directory_iterator(scenario)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && name.rfind("experiment_law_", 0) == 0 && e.path().extension() == ".xml") {
      laws.push_back(e.path());
    }
  }
  if (laws.empty()) return laws;
  std::sort(laws.begin(), laws.end());
  laws.insert(laws.begin(), scenario / "experiment.xml");
  return laws;
}

// check's verdict on the case's attack under the experiment's law: set membership, the
// attacked equilibrium and its string stability (the nominal ones without an attack).
void Judge(const Experiment& exp, LawCase& c) {
  const CheckReport check = CheckAttacks(exp.attacks, &exp, CheckOptions{});
  const StabilityAnalysis* st = &check.nominal;
  c.stealth = "-";
  if (!check.attacks.empty()) {
    const AttackCheck& a = check.attacks.front();
    c.stealth = (a.set.in_set ? "in " : "not in ") + a.set.set;
    st = &a.stability;
  }
  const VehicleLinearisation& v = st->vehicle;
  c.attacked_spacing_m = v.equilibrium.exists ? v.equilibrium.spacing : NAN;
  c.string_stable = !v.available ? "-" : st->string_stable ? "yes" : "no";
}

std::string LawName(const Experiment& exp) {
  std::string out;
  for (const auto& [id, spec] : exp.controllers) {
    out += (out.empty() ? "" : ", ") + spec.model + " (" + id + ")";
  }
  return out;
}

}  // namespace

std::vector<LawCase> RunLawCases(const fs::path& scenario, const std::vector<fs::path>& cases,
                                 const std::string& command_line) {
  std::vector<Experiment> exps;
  std::vector<LawCase> out;
  for (const auto& law : LawExperiments(scenario)) {
    for (const auto& c : cases) {
      exps.push_back(LoadExperiment(law, c));
      LawCase lc;
      lc.law = LawName(exps.back());
      lc.experiment = law.filename().string();
      lc.name = c.stem().string();
      out.push_back(std::move(lc));
    }
  }
  for (size_t i = 0; i < exps.size(); ++i) {
    out[i].summary = RunInMemory(exps[i], command_line);
    Judge(exps[i], out[i]);
    std::cout << "ran " << out[i].name << " with " << out[i].law << " (" << out[i].experiment
              << ")\n";
  }
  return out;
}

}  // namespace accattack::cli
