// Bond stress-slip law of a bar node against the surrounding concrete: a
// tabulated monotonic envelope tau_env(|s|) (mirrored for negative slip) with
// unloading and reloading on a constant stiffness k_u and a memory of the
// largest slip of each sign. SI units: slip in m, stress in Pa.
//
// Envelope table: points (s_i, tau_i), i = 0..n-1, s_0 = 0, tau_0 = 0, s
// strictly increasing; between s_{i-1} and s_i
//   tau = tau_{i-1} + (tau_i - tau_{i-1}) ((s - s_{i-1})/(s_i - s_{i-1}))^p_i
// (p_i: shape of the segment reaching point i, 1 = linear; the fib MC2010
// ascending branch tau_max (s/s1)^alpha is the first segment with p_1 =
// alpha, exactly); constant tau_{n-1} beyond.
// The MC2010 law (bond_host.cpp, BondLawMC2010) fills this same table, so one
// kernel serves both.
//
// Cyclic rule (Eligehausen, Popov & Bertero 1983, UCB/EERC-83/23, simplified:
// no degradation of the envelope with dissipated energy). The stress is the
// elastic predictor tau_old + k_u (s - s_old) clamped to [L(s), U(s)]:
//   U(s) = max(tau_g, tau_env(s))                              s >= s_max+
//        = max(tau_g, tau_env(s_max+) - k_u (s_max+ - s))       s <  s_max+
//   L(s) = -max(tau_g, tau_env(-s))                            s <= s_max-
//        = -max(tau_g, tau_env(-s_max-) - k_u (s - s_max-))     s >  s_max-
//   tau_g = min(tau_gap, tau_env(max(s_max+, -s_max-)))  (friction in the opened gap)
// so that: loading past the largest slip follows the envelope; unloading goes
// down on k_u; a reversal slides at the frictional level -tau_g (EPB's
// friction branch); reloading climbs on k_u, slides at +tau_g, and returns to
// the envelope exactly at the previous largest slip (the line through
// (s_max+, tau_env(s_max+)) with slope k_u). tau_g is capped by the envelope
// at the largest slip reached so a virgin branch is never lifted, and U >= 0
// >= L always. With alpha < 1 the envelope has an infinite slope at s = 0;
// the elastic predictor caps the initial stiffness at k_u (the stress is
// k_u s until that line meets the envelope), which bounds the bond's stable dt.
#pragma once

#include <math.h>

#include "core/hostdevice.hpp"

enum { BOND_TABLE_MAX = 32 };

struct BondLaw {
  int n;                      // table points
  double s[BOND_TABLE_MAX];   // slip, m (s[0] = 0, strictly increasing)
  double tau[BOND_TABLE_MAX]; // bond stress, Pa (tau[0] = 0, >= 0)
  double p[BOND_TABLE_MAX];   // shape exponent of the segment reaching point i (p[0] unused)
  double k_unload;            // unload/reload stiffness k_u, Pa/m
  double tau_gap;             // friction level in the opened gap, Pa
};

// History of one bar node (checkpointed as BOND_HIST_SIZE doubles).
struct BondHist {
  double s;         // slip at the last update, m
  double s_max_pos; // largest positive slip reached, m (>= 0)
  double s_max_neg; // largest negative slip reached, m (<= 0)
  double tau;       // bond stress at the last update, Pa (output)
  double work;      // axial bond work per unit area, J/m^2 (sum of tau ds, trapezoidal)
  double uc[3];     // displacement of the intact concrete point, m (-bond_concrete_point intact; bond_kern.hpp)
};
enum { BOND_HIST_SIZE = 8 };
static_assert(sizeof(BondHist) == BOND_HIST_SIZE * sizeof(double), "BondHist is checkpointed as BOND_HIST_SIZE doubles");

// Monotonic envelope at |s|.
RC_HDI double BondEnvelope(const BondLaw &law, double s)
{
  const double a = fabs(s);
  const int n = law.n;
  if (a >= law.s[n - 1]) return law.tau[n - 1];
  int i = 0;
  while (i < n - 2 && a >= law.s[i + 1]) ++i;
  const double r = (a - law.s[i]) / (law.s[i + 1] - law.s[i]);
  const double shape = law.p[i + 1] == 1.0 ? r : pow(r, law.p[i + 1]);
  return law.tau[i] + (law.tau[i + 1] - law.tau[i]) * shape;
}

// New bond stress at slip s_new; updates the history (s, s_max+-, tau, work).
// Calling it again with the same slip changes nothing.
RC_HDI double BondLawUpdate(const BondLaw &law, BondHist *h, double s_new)
{
  const double ku = law.k_unload;
  const double smp = h->s_max_pos, smn = h->s_max_neg;
  const double tau_g = fmin(law.tau_gap, BondEnvelope(law, fmax(smp, -smn)));
  double upper, lower;
  if (s_new >= smp)
    upper = fmax(tau_g, BondEnvelope(law, s_new));
  else
    upper = fmax(tau_g, BondEnvelope(law, smp) - ku * (smp - s_new));
  if (s_new <= smn)
    lower = -fmax(tau_g, BondEnvelope(law, s_new));
  else
    lower = -fmax(tau_g, BondEnvelope(law, smn) - ku * (s_new - smn));
  double tau = h->tau + ku * (s_new - h->s);
  tau = fmin(tau, upper);
  tau = fmax(tau, lower);
  h->work += 0.5 * (h->tau + tau) * (s_new - h->s);
  h->s = s_new;
  h->tau = tau;
  h->s_max_pos = fmax(smp, s_new);
  h->s_max_neg = fmin(smn, s_new);
  return tau;
}
