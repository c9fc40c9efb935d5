// A program built against an installed acc-attack: one OVRV acceleration (seed eq. 3.6).
#include <accattack/accattack.h>

#include <cmath>
#include <cstdio>

int main() {
  const accattack::OvrvParams p;  // seed Table 2: k1 = 0.02, k2 = 0.13, eta = 21.51, tau = 1.71
  accattack::Observation obs;
  obs.s = 60.0;   // spacing to the leader [m]
  obs.dv = -1.0;  // the leader is 1 m/s slower [m/s]
  obs.v = 20.0;   // own speed [m/s]
  obs.has_leader = true;

  // a = k1 (s - eta - tau v) + k2 dv = 0.02 (60 - 21.51 - 34.2) + 0.13 (-1) = 0.0858 - 0.13
  const double expected = -0.0442;
  const double a = accattack::OvrvAccel(obs, p);
  std::printf("acc-attack %s: OVRV a = %.4f m/s^2 (expected %.4f)\n", accattack::kVersion, a,
              expected);
  return std::abs(a - expected) < 1e-12 ? 0 : 1;
}
