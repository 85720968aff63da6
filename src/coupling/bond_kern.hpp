// Per-node kernels of the bar-concrete bond: each bar node a is tied to the
// concrete particles j within the kernel support of its reference position
// by fixed Shepard weights w_aj (sum_j w_aj = 1, set up once).
//   u_c = sum_j w_aj (x_j - x0_j),   v_c = sum_j w_aj v_j     (concrete at the node)
//   d = u_a - u_c,  slip s = d . t_a,  d_perp = d - s t_a
//   F_a = -tau(s) A_a t_a - k_perp d_perp - c_perp (v_a - v_c)_perp   (on the bar node)
//   F_j = -w_aj F_a                                              (on the particles)
// sum_j w_aj = 1 makes the pair exactly momentum conserving.
//
// The concrete point (option -bond_concrete_point):
//   fixed   as above: every particle of the stencil, failed or not.
//   intact  only the particles that have not failed (failed_j = 0), with
//           weights w~_aj = w_aj / W_a, W_a = sum over them of w_aj, and the
//           point's displacement integrated from their mean velocity,
//             u_c^n = u_c^{n-1} + dt^{n-1/2} v_c,   v_c = sum_j w~_aj v_j^{n-1/2},
//           a history of the node (BondHist::uc). A particle that fails only
//           drops out of the mean velocity: u_c is continuous, so the tie is
//           never suddenly stretched (the positional mean sum_j w~ (x_j - x0_j)
//           jumps by the failed particle's offset from the others: debris
//           sliding out of a crack then pulls the bar, or its loss stretches
//           the tie and puts in energy that was never there; docs/VALIDATION.md).
//           While no particle fails it is the fixed point (x^n - x^{n-1} =
//           dt v^{n-1/2}), to rounding. The mass-form tie is resized to the
//           intact point's effective mass (never stiffer than at set-up) so
//           that it stays stable when few particles remain; a node whose
//           whole stencil has failed is free.
// Plain data, RC_HDI: shared by the host loop (bond_host.cpp) and CUDA.
#pragma once

#include <math.h>

#include "core/hostdevice.hpp"
#include "core/status.hpp"
#include "core/tensor.hpp"
#include "coupling/bond_law.hpp"

// Transverse tie stiffness forms (option -bond_tie).
enum BondTieType : int {
  // k_perp = 0.5 s m* / dt_ref^2, m* = min(m_a, m_c), m_c = 1/sum_j w_aj^2/m_j
  // the effective mass of the interpolated concrete point: the same
  // stability-sized penalty as the contact's mass form (LS-DYNA SOFT=1), a
  // tie as stiff as the time step allows (omega dt_ref <= sqrt(s)).
  BOND_TIE_MASS = 0,
  // k_perp = k_area A_a with a radial bond stiffness per unit area k_area (Pa/m).
  BOND_TIE_AREA = 1
};

// Concrete point of a node (option -bond_concrete_point; see the top of this file).
enum BondPointType : int { BOND_POINT_FIXED = 0, BOND_POINT_INTACT = 1 };

// An intact point with less than this share of the stencil's weight left is
// released (the node is free): W_a is 1 at set-up.
#define BOND_INTACT_RELEASE 1e-6

struct BondParams {
  int tie;          // BondTieType
  int point;        // BondPointType
  double tie_scale; // s of the mass form
  double tie_k_area;  // Pa/m, stiffness per unit bond area of the area form
  double tie_damping; // fraction of critical damping of the tie (0 = none)
  double dt_ref;      // s, time step the mass form is sized for
  int kernel;         // SphKernelType of the interpolation weights
  double h;           // m, smoothing length (support 2h)
};

// Output of one bar node.
struct BondNodeForce {
  double F[3];    // force on the bar node, N (particles get -w_aj F)
  double slip;    // m
  double tau;     // Pa
  double power;   // F . (v_a - v_c): rate of work of the node-concrete pair, W
  double e_tie;   // 0.5 k_perp |d_perp|^2, J
  double dwork;   // axial bond work of this update, J
};

// Concrete displacement and velocity interpolated at a bar node.
RC_HDI void BondConcreteMotion(int nnb, const int *nbr, const double *w, const double *px, const double *px0, const double *pv,
                               double u_c[3], double v_c[3])
{
  for (int d = 0; d < 3; ++d) u_c[d] = v_c[d] = 0.0;
  for (int i = 0; i < nnb; ++i) {
    const int j = nbr[i];
    for (int d = 0; d < 3; ++d) {
      u_c[d] += w[i] * (px[3 * j + d] - px0[3 * j + d]);
      v_c[d] += w[i] * pv[3 * j + d];
    }
  }
}

// Inverse effective mass of the interpolated concrete point, sum_j w_j^2 / m_j
// (over this stencil; its mass is 1 / the sum over every part of the stencil).
RC_HDI double BondConcreteInvMass(int nnb, const int *nbr, const double *w, const double *pm)
{
  double inv = 0.0;
  for (int i = 0; i < nnb; ++i) inv += w[i] * w[i] / pm[nbr[i]];
  return inv;
}

// Transverse tie stiffness of a node (m_a <= 0: bar node fixed, rigid).
RC_HDI double BondTieStiffness(const BondParams &par, double m_a, double m_c, double area)
{
  if (par.tie == BOND_TIE_AREA) return par.tie_k_area * area;
  const double m_star = m_a > 0.0 ? fmin(m_a, m_c) : m_c;
  return 0.5 * par.tie_scale * m_star / (par.dt_ref * par.dt_ref);
}

// Weight of stencil entry (w, particle failure flag) in the node's concrete
// point: w (fixed point) or w / W_a for an intact particle, 0 for a failed
// one (intact point; W_a of BondIntactPoint). The particles' share of the
// node force and the work increment use it.
RC_HDI double BondEntryWeight(int point, double w, double failed, double W_a)
{
  if (point != BOND_POINT_INTACT) return w;
  return failed == 0.0 ? w / W_a : 0.0;
}

// The concrete velocity at a node with the weights of its last force
// (BondEntryWeight; W_a of that force, 1 with the fixed point): the velocity
// the node's work increment pairs with its force. A released intact point
// gives 0 (its force is 0).
RC_HDI void BondConcreteVelocityAt(int point, int nnb, const int *nbr, const double *w, const double *failed, double W_a, const double *pv,
                                   double v_c[3])
{
  for (int d = 0; d < 3; ++d) v_c[d] = 0.0;
  const bool intact = point == BOND_POINT_INTACT;
  if (intact && !(W_a > BOND_INTACT_RELEASE)) return;
  for (int i = 0; i < nnb; ++i) {
    const int j = nbr[i];
    const double wi = intact ? BondEntryWeight(point, w[i], failed[j], W_a) : w[i];
    for (int d = 0; d < 3; ++d) v_c[d] += wi * pv[3 * j + d];
  }
}

// Sums of the intact point over a stencil (or one rank's part of it), into
// s[BOND_MOTION_SIZE]: s[0..2] = sum w_j v_j, s[3] = W = sum w_j, s[4] =
// sum w_j^2 / m_j, over the particles that have not failed; s[5] = 0.
enum { BOND_MOTION_SIZE = 6 }; // doubles per node of the concrete-motion sums (either point)
RC_HDI void BondIntactSums(int nnb, const int *nbr, const double *w, const double *failed, const double *pm, const double *pv, double s[6])
{
  for (int k = 0; k < 6; ++k) s[k] = 0.0;
  for (int i = 0; i < nnb; ++i) {
    const int j = nbr[i];
    if (failed[j] != 0.0) continue;
    for (int d = 0; d < 3; ++d) s[d] += w[i] * pv[3 * j + d];
    s[3] += w[i];
    s[4] += w[i] * w[i] / pm[j];
  }
}

// The intact point of a node from its sums s (BondIntactSums, over the whole
// stencil): v_c, u_c = h->uc + dts_drift v_c (dts_drift: the time step that
// moved the particles to their present positions, 0 at the first step),
// stored in h->uc; the tie (k, c) from the set-up one (k0, c0), the mass form
// capped at 0.5 s m_c / dt_ref^2 of the intact point's effective mass m_c =
// W^2 / s[4] (c scaled with sqrt(k / k0)). *W_out = W. Returns 0 when the
// point is released (W below BOND_INTACT_RELEASE): the node is then free.
RC_HDI int BondIntactPoint(const BondParams &par, const double s[6], double dts_drift, double k0, double c0, BondHist *h, double u_c[3],
                           double v_c[3], double *k, double *c, double *W_out)
{
  const double W = s[3];
  *W_out = W;
  if (!(W > BOND_INTACT_RELEASE)) {
    for (int d = 0; d < 3; ++d) v_c[d] = 0.0, u_c[d] = h->uc[d];
    *k = *c = 0.0;
    return 0;
  }
  for (int d = 0; d < 3; ++d) {
    v_c[d] = s[d] / W;
    u_c[d] = h->uc[d] + dts_drift * v_c[d];
    h->uc[d] = u_c[d];
  }
  *k = k0, *c = c0;
  if (par.tie == BOND_TIE_MASS) {
    const double k_max = 0.5 * par.tie_scale * (W * W / s[4]) / (par.dt_ref * par.dt_ref);
    if (k_max < k0) *c = c0 * sqrt(k_max / k0), *k = k_max;
  }
  return 1;
}

// Force on one bar node; updates its bond history.
RC_HDI int BondNodeEvaluate(const BondLaw &law, const double u_a[3], const double v_a[3], const double u_c[3], const double v_c[3],
                            const double t[3], double area, double k_perp, double c_perp, BondHist *h, BondNodeForce *out)
{
  double d[3], vr[3];
  Vec3Sub(u_a, u_c, d);
  Vec3Sub(v_a, v_c, vr);
  const double s = Vec3Dot(d, t);
  const double vs = Vec3Dot(vr, t);
  const double work0 = h->work;
  const double tau = BondLawUpdate(law, h, s);
  double dp2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double dp = d[k] - s * t[k];
    const double vp = vr[k] - vs * t[k];
    dp2 += dp * dp;
    out->F[k] = -tau * area * t[k] - k_perp * dp - c_perp * vp;
  }
  out->slip = s;
  out->tau = tau;
  out->power = Vec3Dot(out->F, vr);
  out->e_tie = 0.5 * k_perp * dp2;
  out->dwork = area * (h->work - work0);
  int status = RC_STATUS_OK;
  if (!IsFinite(out->F[0]) || !IsFinite(out->F[1]) || !IsFinite(out->F[2])) status |= RC_STATUS_NAN;
  return status;
}

// Bar node n of the bond (entry a of the interface): its displacement
// u_a = x - X0 from the bar's node arrays, then BondNodeEvaluate with the
// concrete motion (u_c, v_c) at it. The loop body of the host's BondApply and
// of the CUDA bond kernel.
RC_HDI int BondNodeForceAt(const BondLaw &law, int n, const double *bx, const double *bX0, const double *bv, const double u_c[3],
                           const double v_c[3], const double t[3], double area, double k_perp, double c_perp, BondHist *h, BondNodeForce *out)
{
  double u_a[3];
  for (int d = 0; d < 3; ++d) u_a[d] = bx[3 * n + d] - bX0[3 * n + d];
  return BondNodeEvaluate(law, u_a, bv + 3 * n, u_c, v_c, t, area, k_perp, c_perp, h, out);
}

// Adds node a's work rate F_a . (share v_a - v_c) to *w, direction by
// direction (F_a the force on the bar node, v_a its velocity, v_c the
// concrete's at it; share 1, or with several ranks the rank's part of the
// replicated node term: ParComm::body_share).
RC_HDI void BondNodeWorkAdd(const double F[3], const double v_a[3], const double v_c[3], double share, double *w)
{
  for (int d = 0; d < 3; ++d) *w += F[d] * (share * v_a[d] - v_c[d]);
}
