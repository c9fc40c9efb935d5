// acc-attack check ATTACKS.xml [--experiment EXPERIMENT.xml] [--json]
//                  [--s-range LO HI] [--dv-range LO HI] [--speed V] [--samples N]
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "check/check.h"
#include "cli/commands.h"
#include "io/attack_loader.h"
#include "io/experiment.h"
#include "model/validate.h"
#include "util/error.h"
#include "util/json_text.h"

namespace accattack::cli {

namespace {
struct CheckArgs {
  std::string attacks;
  std::string experiment;
  bool json = false;
  std::vector<double> s_range;
  std::vector<double> dv_range;
  std::optional<double> speed;
  long samples = StealthCheckOptions{}.samples;
};

// One variable's domain: the command line beats the attack file, which beats the default.
void ResolveRange(const char* variable, const char* unit, const char* option,
                  const ValueRange& bounds, const std::vector<double>& cli,
                  const std::optional<double>& xml_lo,
                  const std::optional<double>& xml_hi, const std::string& xml_where, double& lo,
                  double& hi, std::string& source) {
  if (!cli.empty()) {
    lo = cli[0];
    hi = cli[1];
    source = option;
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi)) {
      throw InvalidInput(std::string(option) + " " + FormatNumber(lo) + " " + FormatNumber(hi) +
                         ": empty domain, expected finite LO < HI");
    }
    if (!bounds.Contains(lo) || !bounds.Contains(hi)) {
      throw InvalidInput(std::string(option) + " " + FormatNumber(lo) + " " + FormatNumber(hi) +
                         ": expected LO and HI " + bounds.Text());
    }
    return;
  }
  if (xml_lo || xml_hi) {
    lo = xml_lo.value_or(lo);
    hi = xml_hi.value_or(hi);
    source = xml_where;
    if (!(lo < hi)) {
      throw InvalidInput(xml_where + ": <attacks> empty domain: " + variable + " in [" +
                         FormatNumber(lo) + ", " + FormatNumber(hi) + "] " + unit +
                         " (bounds not written in the file are the defaults), expected lo < hi");
    }
  }
}
}  // namespace

Command AddCheckCommand(CLI::App& app, const std::string& /*command_line*/) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* check = app.add_subcommand(
      "check",
      "Classify attacks by the paper's stealth conditions (set C, eq. 3.19; set D, eq. 3.24), "
      "with the equilibrium shift and the linear/string stability they cause");
  check->add_option("attacks", args->attacks, "Attack XML file")->required();
  check->add_option("--experiment", args->experiment,
                    "Experiment XML: its controllers, reference speed and mixed string");
  check->add_flag("--json", args->json, "Print one JSON object instead of the table");
  check->add_option("--s-range", args->s_range, "Spacing domain LO HI [m] (default 0.5 250)")
      ->expected(2);
  check->add_option("--dv-range", args->dv_range,
                    "Relative-speed domain LO HI [m/s] (default -20 20)")
      ->expected(2);
  check->add_option("--speed", args->speed,
                    "Equilibrium speed [m/s] (default: the experiment's referenceSpeed, else 21)");
  check->add_option("--samples", args->samples, "Sample points per variable, ends included")
      ->capture_default_str();

  return {check, [args]() {
            std::optional<Experiment> exp;
            AttackSet standalone;
            if (!args->experiment.empty()) {
              exp.emplace(LoadExperiment(args->experiment, std::filesystem::path(args->attacks)));
            } else {
              standalone = LoadAttacks(args->attacks);
            }
            const AttackSet& attacks = exp ? exp->attacks : standalone;

            CheckOptions opt;
            StealthDomain& d = opt.stealth.domain;
            ResolveRange("s", "m", "--s-range", kSpacingDomainRange, args->s_range,
                         attacks.domain.s_min, attacks.domain.s_max, attacks.domain.where,
                         d.s_min, d.s_max, opt.s_range_source);
            ResolveRange("dv", "m/s", "--dv-range", kRelativeSpeedDomainRange, args->dv_range,
                         attacks.domain.dv_min, attacks.domain.dv_max, attacks.domain.where,
                         d.dv_min, d.dv_max, opt.dv_range_source);
            opt.stealth.samples = args->samples;
            opt.speed = args->speed;

            const CheckReport report = CheckAttacks(attacks, exp ? &*exp : nullptr, opt);
            if (args->json) {
              std::cout << DumpJson(CheckReportToJson(report), 2) << "\n";
            } else {
              std::cout << FormatCheckReport(report);
            }
            return 0;
          }};
}

}  // namespace accattack::cli
