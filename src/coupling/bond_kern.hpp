// Per-node kernels of the bar-concrete bond: each bar node a is tied to the
// concrete particles j within the kernel support of its reference position
// by fixed Shepard weights w_aj (sum_j w_aj = 1, set up once).
//   u_c = sum_j w_aj (x_j - x0_j),   v_c = sum_j w_aj v_j     (concrete at the node)
//   d = u_a - u_c,  slip s = d . t_a,  d_perp = d - s t_a
//   F_a = -tau(s) A_a t_a - k_perp d_perp - c_perp (v_a - v_c)_perp   (on the bar node)
//   F_j = -w_aj F_a                                              (on the particles)
// sum_j w_aj = 1 makes the pair exactly momentum conserving.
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

struct BondParams {
  int tie;          // BondTieType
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
