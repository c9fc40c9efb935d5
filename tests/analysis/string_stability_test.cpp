// Linear stability under attack: the homogeneous criterion and its closed-form peak, Eigen's
// eigenvalues against the characteristic polynomial, and the paper's mixed string.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "analysis/string_stability.h"
#include "check/vehicle_string.h"
#include "io/experiment.h"
#include "test_util.h"

namespace accattack {
namespace {

using testing::PaperDir;

// Brute force: |G(j omega)| on a very fine grid, independent of the golden-section refinement.
double BruteForcePeak(const std::vector<RdcPartials>& chain) {
  double best = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const double omega = std::pow(10.0, -4.0 + 6.0 * i / 200000.0);
    std::complex<double> g = 1.0;
    for (const auto& f : chain) {
      const std::complex<double> p(0.0, omega);
      g *= (f.f_dv * p + f.f_s) / (p * p + (f.f_dv - f.f_v) * p + f.f_s);
    }
    best = std::max(best, std::abs(g));
  }
  return best;
}

TEST(StringStability, NominalTable2OvrvIsStringUnstableMatchingTheClosedForm) {
  const OvrvParams p;  // seed Table 2: k1 = 0.02, k2 = 0.13, tau = 1.71
  const RdcPartials f{p.k1, p.k2, -p.k1 * p.tau};
  // f_v^2 - 2 f_dv f_v - 2 f_s = 0.0342^2 + 2 * 0.13 * 0.0342 - 0.04, by hand:
  const double by_hand = 0.00116964 + 0.008892 - 0.04;
  EXPECT_NEAR(StringStabilityCriterion(f), by_hand, 1e-15);
  EXPECT_LT(StringStabilityCriterion(f), 0.0);
  // Some omega amplifies: |G| > 1. Closed-form peak = brute-force peak = refined peak.
  const PeakGain closed = HomogeneousPeakGain(f);
  EXPECT_GT(closed.gain, 1.0);
  EXPECT_NEAR(closed.gain, BruteForcePeak({f}), 1e-6);
  const PeakGain refined = MaxStringGain({f});
  EXPECT_NEAR(refined.gain, closed.gain, 1e-9);
  EXPECT_NEAR(refined.omega, closed.omega, 1e-4);
  // At the closed-form frequency the ratio is exactly that gain.
  EXPECT_NEAR(std::abs(SpeedTransfer(f, closed.omega)), closed.gain, 1e-12);
}

TEST(StringStability, CriterionSignDecidesWhetherAnyFrequencyAmplifies) {
  // A strongly damped OVRV (k2 large) is string-stable: criterion >= 0, peak = 1 at omega -> 0.
  const RdcPartials stable{0.02, 0.6, -0.0342};
  EXPECT_GE(StringStabilityCriterion(stable), 0.0);
  EXPECT_DOUBLE_EQ(HomogeneousPeakGain(stable).gain, 1.0);
  EXPECT_LE(BruteForcePeak({stable}), 1.0 + 1e-12);
  EXPECT_LE(MaxStringGain({stable}).gain, 1.0 + 1e-12);
  // Scan of attacked OVRVs (additive linear g1 = r1 s, g2 = r2 s in C): the sign of the
  // criterion predicts the brute-force peak every time.
  for (double r1 : {0.0, -0.3, -0.6, -0.9}) {
    for (double r2 : {0.0, -0.5, -0.9}) {
      const RdcPartials f{0.02 * (1 + r1), 0.13 * (1 + r2), -0.0342};
      const double peak = BruteForcePeak({f});
      if (StringStabilityCriterion(f) < 0.0) {
        EXPECT_GT(peak, 1.0) << r1 << " " << r2;
        EXPECT_NEAR(HomogeneousPeakGain(f).gain, peak, 1e-6) << r1 << " " << r2;
      } else {
        EXPECT_LE(peak, 1.0 + 1e-12) << r1 << " " << r2;
      }
    }
  }
}

TEST(StringStability, EigenvaluesAreTheRootsOfTheCharacteristicPolynomial) {
  // One follower: lambda^2 + (f_dv - f_v) lambda + f_s = 0.
  for (const RdcPartials& f : {RdcPartials{0.02, 0.13, -0.0342}, RdcPartials{0.22, -0.52, -0.0342},
                               RdcPartials{0.4018, -2.34, -0.0342}}) {
    const auto eig = SortedEigenvalues(StringStateMatrix({f}));
    ASSERT_EQ(eig.size(), 2u);
    const double b = f.f_dv - f.f_v;
    const std::complex<double> disc = std::sqrt(std::complex<double>(b * b - 4.0 * f.f_s, 0.0));
    const std::complex<double> r1 = (-b + disc) / 2.0, r2 = (-b - disc) / 2.0;
    const bool match = (std::abs(eig[0] - r1) < 1e-12 && std::abs(eig[1] - r2) < 1e-12) ||
                       (std::abs(eig[0] - r2) < 1e-12 && std::abs(eig[1] - r1) < 1e-12);
    EXPECT_TRUE(match) << eig[0] << " " << eig[1] << " vs " << r1 << " " << r2;
  }
  // A string's matrix is block lower-triangular: its spectrum is the union of the blocks'.
  const RdcPartials a{0.02, 0.13, -0.0342}, b{0.05, 0.4, -0.16};
  const auto all = SortedEigenvalues(StringStateMatrix({a, b, a}));
  ASSERT_EQ(all.size(), 6u);
  auto expected = SortedEigenvalues(StringStateMatrix({a}));
  for (const auto& e : SortedEigenvalues(StringStateMatrix({b}))) expected.push_back(e);
  for (const auto& e : SortedEigenvalues(StringStateMatrix({a}))) expected.push_back(e);
  for (const auto& e : expected) {
    double nearest = 1e9;
    for (const auto& x : all) nearest = std::min(nearest, std::abs(x - e));
    EXPECT_LT(nearest, 1e-6) << e;
  }
}

TEST(StringStability, HeadToTailGainOfAMixedChainMatchesBruteForce) {
  const RdcPartials ovrv{0.02, 0.13, -0.0342};
  const IdmParams idm;
  const double s = IdmEquilibriumSpacing(21.0, idm);
  const RdcPartials human = IdmPartials({s, 0.0, 21.0, true}, idm);
  EXPECT_GT(StringStabilityCriterion(human), 0.0);  // Table 1 IDM at 21 m/s damps
  const std::vector<RdcPartials> chain{ovrv, human, human, human};
  EXPECT_NEAR(MaxStringGain(chain).gain, BruteForcePeak(chain), 1e-6);
}

TEST(VehicleString, PaperScenarioIsV1ProfileV2OvrvThenEightSumoIdms) {
  const Experiment exp = LoadExperiment(PaperDir() / "experiment.xml");
  const VehicleString vs = ReadVehicleString(exp);
  ASSERT_TRUE(vs.problem.empty()) << vs.problem;
  ASSERT_EQ(vs.vehicles.size(), 10u);
  EXPECT_EQ(vs.vehicles[0].id, "v1");
  EXPECT_EQ(vs.vehicles[0].kind, StringVehicle::Kind::kProfile);
  EXPECT_EQ(vs.vehicles[1].id, "v2");
  EXPECT_EQ(vs.vehicles[1].kind, StringVehicle::Kind::kAcc);
  EXPECT_EQ(vs.vehicles[1].controller_id, "ovrv");
  for (size_t i = 2; i < 10; ++i) {
    EXPECT_EQ(vs.vehicles[i].id, "v" + std::to_string(i + 1));
    ASSERT_EQ(vs.vehicles[i].kind, StringVehicle::Kind::kSumoIdm) << vs.vehicles[i].note;
    // seed Table 1, read back from paper.rou.xml's vType (lane speed 33.34 > maxSpeed 30).
    const IdmParams& p = vs.vehicles[i].idm;
    EXPECT_DOUBLE_EQ(p.v0, 30.0);
    EXPECT_DOUBLE_EQ(p.T, 1.5);
    EXPECT_DOUBLE_EQ(p.s0, 2.0);
    EXPECT_DOUBLE_EQ(p.a, 1.4);
    EXPECT_DOUBLE_EQ(p.b, 2.0);
    EXPECT_DOUBLE_EQ(p.delta, 4.0);
  }
}

}  // namespace
}  // namespace accattack
