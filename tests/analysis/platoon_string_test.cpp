// The platoon laws' string stability behind an engine lag (analysis/string_stability.h,
// model/string_transfer.h, each law's PlatoonTransfer; docs/check.md "Platoon string
// stability"), and `acc-attack check` reading a controller's actuatorLag.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/string_stability.h"
#include "model/laws/consensus_law.h"
#include "model/laws/flatbed_law.h"
#include "model/laws/path_law.h"
#include "model/laws/plexe_acc_law.h"
#include "model/laws/ploeg_law.h"
#include "test_util.h"

namespace accattack {
namespace {

using testing::ReadText;
using testing::RunCli;
using testing::SourceDir;
using testing::TempDir;
using testing::WriteText;

const Observation kEq{20.0, 0.0, 25.0, true};

PloegLaw Ploeg(double h) {
  PloegParams p;
  p.h = h;
  return PloegLaw(p);
}

// Without a lag Ploeg's closed loop is 1 / (h p + 1) (Ploeg et al. 2011): string-stable at
// every h. Behind the lag its feed-forward (the predecessor's realised acceleration) is late:
// the bound h_min(tau) separates |Gamma| <= 1 from > 1, and SUMO's defaults (h 0.5 behind
// tauEngine 0.5) amplify.
TEST(PlatoonString, PloegNeedsATimeHeadwayAboveTheClosedFormBoundBehindALag) {
  const FollowerTransfer lagless = Ploeg(0.5).PlatoonTransfer(kEq, 0.0);
  for (double w : {0.01, 0.3, 2.0, 30.0}) {
    EXPECT_NEAR(std::abs(TransferAt(lagless, w) - 1.0 / std::complex<double>(1.0, 0.5 * w)), 0.0,
                1e-12)
        << w;
  }
  EXPECT_LE(TransferPeakGain(lagless).gain, 1.0 + 1e-12);
  EXPECT_EQ(PloegMinH(0.2, 0.7, 0.0), 0.0);
  const double h_min = PloegMinH(0.2, 0.7, 0.5);
  // An independent brute-force evaluation of the max (Python, 20001 frequencies): 1.36931.
  EXPECT_NEAR(h_min, 1.3693, 1e-3);
  EXPECT_GT(TransferPeakGain(Ploeg(0.98 * h_min).PlatoonTransfer(kEq, 0.5)).gain, 1.0 + 1e-4);
  EXPECT_LE(TransferPeakGain(Ploeg(1.02 * h_min).PlatoonTransfer(kEq, 0.5)).gain, 1.0 + 1e-9);
  EXPECT_NEAR(TransferPeakGain(Ploeg(0.5).PlatoonTransfer(kEq, 0.5)).gain, 1.2478, 1e-3);
}

// Without a lag the partials' transfer is seed eq. 2.1-2.3's G; behind a lag tau a memoryless
// law stays string-stable up to tau_max = 1 / (2 (f_dv - f_v - sqrt(C))): PlexeACC's defaults
// (f = (0.0667, 0.667, -0.1), C = 0.01) give 0.75 s, Consensus' (C = 0.303) 0.386 s.
TEST(PlatoonString, AMemorylessLawBehindALagKeepsTheClosedFormBound) {
  const PlexeAccLaw acc{PlexeAccParams{}};
  const RdcPartials f = acc.Linearise(kEq);
  const FollowerTransfer t0 = acc.PlatoonTransfer(kEq, 0.0);
  EXPECT_EQ(t0.model, "partials");
  EXPECT_NEAR(TransferPeakGain(t0).gain, MaxStringGain({f}).gain, 1e-9);
  EXPECT_NEAR(MaxStringStableLag(f), 0.75, 1e-9);
  EXPECT_LE(TransferPeakGain(acc.PlatoonTransfer(kEq, 0.74)).gain, 1.0 + 1e-9);
  EXPECT_GT(TransferPeakGain(acc.PlatoonTransfer(kEq, 0.80)).gain, 1.0 + 1e-6);
  const ConsensusLaw consensus{ConsensusParams{}};
  const RdcPartials g = consensus.Linearise(kEq);
  const double tau_max = MaxStringStableLag(g);
  EXPECT_NEAR(tau_max, 0.386, 1e-3);
  EXPECT_LE(TransferPeakGain(consensus.PlatoonTransfer(kEq, 0.98 * tau_max)).gain, 1.0 + 1e-9);
  EXPECT_GT(TransferPeakGain(consensus.PlatoonTransfer(kEq, 1.02 * tau_max)).gain, 1.0 + 1e-6);
}

// PATH with the platoon leader's data is string-stable by design (Rajamani 2012, section 7.6:
// |eps_i / eps_{i-1}| <= 1 at every frequency), and so is Flatbed; the leader's terms cancel.
// Read as predecessor-only laws (their partials, the leader's speed folded into dv) both
// would amplify: the criterion is negative (-0.08 and -24).
TEST(PlatoonString, LawsReadingThePlatoonLeaderAreStringStableWithoutLag) {
  const PathLaw path{PathParams{}};
  const FlatbedLaw flatbed{FlatbedParams{}};
  for (const CarFollowingLaw* law : {static_cast<const CarFollowingLaw*>(&path),
                                     static_cast<const CarFollowingLaw*>(&flatbed)}) {
    const FollowerTransfer t = law->PlatoonTransfer(kEq, 0.0);
    EXPECT_NE(t.model, "partials") << law->Name();
    EXPECT_LE(TransferPeakGain(t).gain, 1.0 + 1e-9) << law->Name();
    for (const auto& r : PolynomialRoots(t.den)) EXPECT_LT(r.real(), 0.0) << law->Name();
    EXPECT_LT(StringStabilityCriterion(law->Linearise(kEq)), 0.0) << law->Name();
  }
  // PATH's transfer is Rajamani's (a1 p^2 - a3 p - a5) / (p^2 - (a3 + a4) p - a5) at the defaults.
  const FollowerTransfer t = path.PlatoonTransfer(kEq, 0.0);
  EXPECT_NEAR(t.num[0], 0.5, 1e-12);
  EXPECT_NEAR(t.num[1], 0.3, 1e-12);
  EXPECT_NEAR(t.num[2], 0.04, 1e-12);
  EXPECT_NEAR(t.den[2], 0.4, 1e-12);
  // Behind a long enough lag PATH amplifies too (measured boundary 1.65 s).
  EXPECT_LE(TransferPeakGain(path.PlatoonTransfer(kEq, 1.6)).gain, 1.0 + 1e-9);
  EXPECT_GT(TransferPeakGain(path.PlatoonTransfer(kEq, 1.7)).gain, 1.0 + 1e-6);
}

std::string Q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// check reads the controller's actuatorLag: scenarios/platoon/experiment_ploeg.xml is
// string-stable as a platoon without a lag and not with actuatorLag="0.5" (the note names
// h_min = 1.369 s); the paper's OVRV experiment (no lag, no platoon law) has no platoon block.
TEST(CheckCli, PlatoonStringStabilityTakesTheActuatorLag) {
  TempDir dir("check-platoon-lag");
  const auto platoon = SourceDir() / "scenarios" / "platoon";
  std::string xml = ReadText(platoon / "experiment_ploeg.xml");
  xml.replace(xml.find("platoon.sumocfg"), 15, (platoon / "platoon.sumocfg").string());
  xml.replace(xml.find("attacks/baseline.xml"), 20, (platoon / "attacks/baseline.xml").string());
  WriteText(dir / "lagless.xml", xml);
  xml.replace(xml.find("minGap=\"2.5\""), 12, "minGap=\"2.5\" actuatorLag=\"0.5\"");
  WriteText(dir / "lagged.xml", xml);
  const auto check = [&](const std::string& experiment) {
    const auto r = RunCli("check " + Q(platoon / "attacks" / "baseline.xml") + " --experiment " +
                          Q(dir / experiment) + " --json");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output);
  };
  const auto lagless = check("lagless.xml")["nominal"]["platoon_string"];
  EXPECT_EQ(lagless["actuator_lag_s"].get<double>(), 0.0);
  EXPECT_TRUE(lagless["string_stable"].get<bool>()) << lagless.dump();
  const auto lagged = check("lagged.xml")["nominal"]["platoon_string"];
  EXPECT_EQ(lagged["actuator_lag_s"].get<double>(), 0.5);
  EXPECT_FALSE(lagged["string_stable"].get<bool>()) << lagged.dump();
  EXPECT_NEAR(lagged["peak_gain"].get<double>(), 1.2478, 1e-3);
  EXPECT_NE(lagged["note"].get<std::string>().find("ploegH >= 1.369"), std::string::npos)
      << lagged["note"];
  const auto paper = RunCli("check " + Q(SourceDir() / "scenarios/paper/attacks/case2.xml") +
                            " --experiment " + Q(SourceDir() / "scenarios/paper/experiment.xml") +
                            " --json");
  ASSERT_EQ(paper.exit_code, 0) << paper.output;
  EXPECT_FALSE(nlohmann::json::parse(paper.output)["nominal"].contains("platoon_string"));
}

}  // namespace
}  // namespace accattack
