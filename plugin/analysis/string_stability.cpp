#include "analysis/string_stability.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/error.h"

namespace accattack {

std::complex<double> SpeedTransfer(const RdcPartials& f, double omega) {
  const std::complex<double> p(0.0, omega);
  if (f.f_s == 0.0) {
    // G = f_dv p / (p (p + f_dv - f_v)): cancel the common p so that omega = 0 is defined.
    return f.f_dv / (p + f.f_dv - f.f_v);
  }
  return (f.f_dv * p + f.f_s) / (p * p + (f.f_dv - f.f_v) * p + f.f_s);
}

double StringStabilityCriterion(const RdcPartials& f) {
  return f.f_v * f.f_v - 2.0 * f.f_dv * f.f_v - 2.0 * f.f_s;
}

PeakGain HomogeneousPeakGain(const RdcPartials& f) {
  const double a = f.f_s;
  const double b = f.f_dv * f.f_dv;
  const double c = (f.f_dv - f.f_v) * (f.f_dv - f.f_v);
  const auto gain2 = [&](double x) { return (a * a + b * x) / ((a - x) * (a - x) + c * x); };
  if (a == 0.0) return {c > 0.0 ? std::sqrt(b / c) : std::numeric_limits<double>::infinity(), 0.0};
  const double k = StringStabilityCriterion(f);
  if (k >= 0.0) return {1.0, 0.0};
  // d|G|^2/dx = 0  <=>  b x^2 + 2 a^2 x + a^2 k = 0, one positive root when k < 0.
  const double x = b > 0.0 ? (-a * a + std::abs(a) * std::sqrt(a * a - b * k)) / b : -k / 2.0;
  return {std::sqrt(gain2(x)), std::sqrt(x)};
}

Eigen::MatrixXd StringStateMatrix(const std::vector<RdcPartials>& followers) {
  const Eigen::Index n = static_cast<Eigen::Index>(followers.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const RdcPartials& f = followers[static_cast<size_t>(i)];
    const Eigen::Index s = 2 * i, v = 2 * i + 1;
    a(s, v) = -1.0;
    a(v, s) = f.f_s;
    a(v, v) = f.f_v - f.f_dv;
    if (i > 0) {
      a(s, v - 2) = 1.0;      // + dv of the leader
      a(v, v - 2) = f.f_dv;
    }
  }
  return a;
}

std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& a) {
  std::vector<std::complex<double>> out;
  if (a.rows() == 0) return out;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) {
    throw SimulationError("Eigen could not compute the eigenvalues of the linearised string");
  }
  for (Eigen::Index i = 0; i < solver.eigenvalues().size(); ++i) {
    out.push_back(solver.eigenvalues()(i));
  }
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
  });
  return out;
}

namespace {
// max over omega of gain(omega): its value at 0, a logarithmic grid of `points` frequencies in
// [omega_min, omega_max], refined by golden section around the grid's best.
template <typename Gain>
PeakGain PeakOver(const Gain& gain, double omega_min, double omega_max, int points) {
  PeakGain best{gain(0.0), 0.0};
  points = std::max(points, 3);
  const double lmin = std::log(omega_min), lmax = std::log(omega_max);
  std::vector<double> g(static_cast<size_t>(points));
  int arg = 0;
  for (int i = 0; i < points; ++i) {
    g[i] = gain(std::exp(lmin + (lmax - lmin) * i / (points - 1)));
    if (g[i] > g[arg]) arg = i;
  }
  double a = lmin + (lmax - lmin) * std::max(0, arg - 1) / (points - 1);
  double b = lmin + (lmax - lmin) * std::min(points - 1, arg + 1) / (points - 1);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - phi * (b - a), d = a + phi * (b - a);
  double gc = gain(std::exp(c)), gd = gain(std::exp(d));
  for (int it = 0; it < 100 && b - a > 1e-12; ++it) {
    if (gc >= gd) {
      b = d;
      d = c;
      gd = gc;
      c = b - phi * (b - a);
      gc = gain(std::exp(c));
    } else {
      a = c;
      c = d;
      gc = gd;
      d = a + phi * (b - a);
      gd = gain(std::exp(d));
    }
  }
  const double refined = gc >= gd ? c : d;
  const double g_refined = std::max(gc, gd);
  const double g_grid = g[arg];
  const double omega_grid = std::exp(lmin + (lmax - lmin) * arg / (points - 1));
  if (g_refined >= g_grid && g_refined > best.gain) best = {g_refined, std::exp(refined)};
  if (g_grid > best.gain) best = {g_grid, omega_grid};
  return best;
}

std::complex<double> Evaluate(const std::vector<double>& c, std::complex<double> p) {
  std::complex<double> y = 0.0;
  for (double x : c) y = y * p + x;  // Horner, highest power first
  return y;
}
}  // namespace

PeakGain MaxStringGain(const std::vector<RdcPartials>& followers, double omega_min,
                       double omega_max, int points) {
  const auto gain = [&](double omega) {
    std::complex<double> g = 1.0;
    for (const auto& f : followers) g *= SpeedTransfer(f, omega);
    return std::abs(g);
  };
  if (followers.empty()) return PeakGain{gain(0.0), 0.0};
  return PeakOver(gain, omega_min, omega_max, points);
}

std::complex<double> TransferAt(const FollowerTransfer& t, double omega) {
  const std::complex<double> p(0.0, omega);
  return Evaluate(t.num, p) / Evaluate(t.den, p);
}

PeakGain TransferPeakGain(const FollowerTransfer& t, double omega_min, double omega_max,
                          int points) {
  return PeakOver([&](double omega) { return std::abs(TransferAt(t, omega)); }, omega_min,
                  omega_max, points);
}

double MaxStringStableLag(const RdcPartials& f) {
  const double c = StringStabilityCriterion(f);
  if (c < 0.0) return std::numeric_limits<double>::quiet_NaN();
  const double k = f.f_dv - f.f_v - std::sqrt(c);
  return k > 0.0 ? 1.0 / (2.0 * k) : std::numeric_limits<double>::infinity();
}

std::vector<std::complex<double>> PolynomialRoots(const std::vector<double>& c) {
  size_t first = 0;
  while (first < c.size() && c[first] == 0.0) ++first;
  const Eigen::Index n = static_cast<Eigen::Index>(c.size() - first) - 1;
  if (n < 1) return {};
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) companion(0, j) = -c[first + 1 + j] / c[first];
  for (Eigen::Index i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  return SortedEigenvalues(companion);
}

}  // namespace accattack
