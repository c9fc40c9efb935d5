#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "analysis/linearization.h"
#include "model/string_transfer.h"

namespace accattack {

// Linearising seed eq. 2.1-2.3 around a uniform-speed equilibrium, follower i answers its
// leader's speed perturbation through
//   G_i(p) = (f_dv p + f_s) / (p^2 + (f_dv - f_v) p + f_s).
std::complex<double> SpeedTransfer(const RdcPartials& f, double omega);

// Homogeneous-string criterion f_v^2 - 2 f_dv f_v - 2 f_s: |G(j omega)| <= 1 for every omega
// iff it is >= 0 (expand |G|^2 <= 1: omega^4 + criterion * omega^2 >= 0).
double StringStabilityCriterion(const RdcPartials& f);

// Closed-form sup over omega > 0 of |G(j omega)| for one follower (the peak of
// (f_s^2 + f_dv^2 x) / ((f_s - x)^2 + (f_dv - f_v)^2 x) over x = omega^2 >= 0).
struct PeakGain {
  double gain = 0.0;   // [-]
  double omega = 0.0;  // where it is reached [rad/s] (0: the supremum is the omega -> 0 limit)
};
PeakGain HomogeneousPeakGain(const RdcPartials& f);

// State matrix of followers 1..n behind a head driving at constant speed, state
// (ds_1, dv_1, ..., ds_n, dv_n): ds_i' = dv_{i-1} - dv_i, dv_i' = f_s ds_i + f_dv (dv_{i-1} -
// dv_i) + f_v dv_i. For one follower: [[0, -1], [f_s, f_v - f_dv]].
Eigen::MatrixXd StringStateMatrix(const std::vector<RdcPartials>& followers);

// Eigenvalues (Eigen::EigenSolver), sorted by real part, largest first.
std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& a);

// max over omega of |prod_i G_i(j omega)| (head-to-tail amplification), found on a
// logarithmic grid of `points` frequencies in [omega_min, omega_max] refined by golden section.
PeakGain MaxStringGain(const std::vector<RdcPartials>& followers, double omega_min = 1e-4,
                       double omega_max = 1e2, int points = 4001);

// A platoon follower's transfer (model/string_transfer.h: the law's PlatoonTransfer, with the
// engine lag in the plant) at p = j omega, and the max over omega of its modulus, found as
// MaxStringGain does. A homogeneous platoon is string-stable iff its follower is stable (every
// root of den in the open left half plane) and this peak is <= 1.
std::complex<double> TransferAt(const FollowerTransfer& t, double omega);
PeakGain TransferPeakGain(const FollowerTransfer& t, double omega_min = 1e-4,
                          double omega_max = 1e2, int points = 4001);

// The largest first-order engine lag tau [s] behind which a homogeneous string of the
// memoryless law f (its transfer LaggedFollowerTransfer(GainsOf(f), tau)) keeps |H| <= 1:
// expanding |H(j w)|^2 <= 1 gives C + (1 - 2 tau k) x + tau^2 x^2 >= 0 for x = w^2 >= 0, with
// C = StringStabilityCriterion(f) and k = f_dv - f_v, so it holds iff C >= 0 and
// tau <= 1 / (2 (k - sqrt(C))). NaN if C < 0 (unstable without a lag), +inf if k <= sqrt(C).
double MaxStringStableLag(const RdcPartials& f);

// Roots of the polynomial c (highest power first; leading zeros dropped), sorted as
// SortedEigenvalues (the eigenvalues of its companion matrix).
std::vector<std::complex<double>> PolynomialRoots(const std::vector<double>& c);

}  // namespace accattack
