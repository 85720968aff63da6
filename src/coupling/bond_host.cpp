// Bond laws, setup and host loops of the bar-concrete bond (kernels in
// bond_law.hpp and bond_kern.hpp).
#include "coupling/bond_host.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sph/sph_kernel.hpp"

namespace {

const int FIX_ALL = FEM_FIX_X | FEM_FIX_Y | FEM_FIX_Z;
const double MPA = 1e6, MM = 1e-3;

// Unload/reload stiffness default: ~200 MPa/mm, the value Eligehausen, Popov &
// Bertero (1983, UCB/EERC-83/23) used for ribbed bars (restated in the
// project reference shared/reference/cscm/CSCM.md sec. 11).
const double BOND_K_UNLOAD_DEFAULT = 200.0 * MPA / MM;

} // namespace

double BondFcmFromFck(double fck) { return fck + 8.0 * MPA; }

PetscErrorCode BondLawFromTable(int n, const double s[], const double tau[], const double p[], double k_unload, double gap_factor,
                                BondLaw *law)
{
  PetscFunctionBeginUser;
  PetscCheck(n >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bond_table_slip: need at least one point, got %d", n);
  const int lead = s[0] > 0.0 ? 1 : 0; // prepend the origin
  PetscCheck(n + lead <= BOND_TABLE_MAX, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-bond_table_slip: at most %d points (with the origin), got %d", (int)BOND_TABLE_MAX, n + lead);
  PetscCheck(k_unload > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bond_unload_stiffness %g must be > 0 Pa/m", k_unload);
  PetscCheck(gap_factor >= 0.0 && gap_factor <= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-bond_gap_friction %g must be in [0, 1]", gap_factor);
  law->n = n + lead;
  if (lead) law->s[0] = 0.0, law->tau[0] = 0.0, law->p[0] = 1.0;
  for (int i = 0; i < n; ++i) {
    PetscCheck(s[i] >= 0.0 && (i == 0 || s[i] > s[i - 1]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "-bond_table_slip: slips must be >= 0 and strictly increasing (point %d: %g)", i, s[i]);
    PetscCheck(tau[i] >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bond_table_tau: point %d is %g, must be >= 0 Pa", i, tau[i]);
    PetscCheck(i > 0 || lead || tau[0] == 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "-bond_table_tau: the stress at zero slip must be 0, got %g", tau[0]);
    const double pi = p ? p[i] : 1.0;
    PetscCheck(pi > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bond_table_exponent: point %d is %g, must be > 0", i, pi);
    law->s[lead + i] = s[i];
    law->tau[lead + i] = tau[i];
    law->p[lead + i] = pi;
  }
  for (int i = law->n; i < BOND_TABLE_MAX; ++i) law->s[i] = law->tau[i] = 0.0, law->p[i] = 1.0;
  law->k_unload = k_unload;
  law->tau_gap = gap_factor * law->tau[law->n - 1];
  PetscFunctionReturn(0);
}

// fib Model Code 2010 (fib 2013), sec. 6.1.1.1, Eq. 6.1-1 and Table 6.1-1,
// ribbed bars, eps_s < eps_sy; restated in shared/reference/cscm/CSCM.md
// sec. 11 and checked against fib-international/structuralcodes
// (codes/mc2010/_interface_concrete_steel_rebar.py).
//   Pull-out (confined):          good bond           other
//     tau_max                     2.5 sqrt(fcm)       1.25 sqrt(fcm)   (MPa)
//     s1 / s2 / s3                1.0 / 2.0 / c_clear 1.8 / 3.6 / c_clear (mm)
//     alpha                       0.4                 0.4
//     tau_f                       0.4 tau_max         0.4 tau_max
//   Splitting: tau_bu,split = eta2 6.5 (fcm/25)^0.25 (25/phi)^0.2
//                 [(c_min/phi)^0.33 (c_max/c_min)^0.1 + k_m K_tr]   (Eq. 6.1-5),
//     eta2 = 1.0 good / 0.7 other; s1 = s2 = s1,PO (tau_bu,split/tau_max)^(1/alpha);
//     s3 = 1.2 s1 (unconfined) or 0.5 c_clear (stirrups); tau_f = 0 (unconfined)
//     or 0.4 tau_bu,split (stirrups).
// Splitting governs only when tau_bu,split < tau_max; otherwise pull-out.
PetscErrorCode BondLawMC2010(const BondMC2010Input &in, double k_unload, double gap_factor, BondLaw *law)
{
  PetscFunctionBeginUser;
  const double fcm = in.fcm / MPA;
  PetscCheck(fcm > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "bond law: concrete mean strength fcm %g Pa must be > 0", in.fcm);
  PetscCheck(in.condition == BOND_GOOD || in.condition == BOND_OTHER, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-bond_condition must be good or other");
  PetscCheck(in.mode == BOND_PULLOUT || in.mode == BOND_SPLITTING, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-bond_failure must be pullout or splitting");
  const bool good = in.condition == BOND_GOOD;
  const double alpha = 0.4;
  const double tau_max = (good ? 2.5 : 1.25) * std::sqrt(fcm) * MPA;
  const double s1_po = (good ? 1.0 : 1.8) * MM, s2_po = (good ? 2.0 : 3.6) * MM;
  bool splitting = in.mode == BOND_SPLITTING;
  double tau_split = 0.0;
  if (splitting) {
    PetscCheck(in.phi > 0.0 && in.c_min > 0.0 && in.c_max >= in.c_min, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "-bond_failure splitting needs phi > 0, -bond_cover_min > 0 and -bond_cover_max >= -bond_cover_min (got %g, %g, %g m)",
               in.phi, in.c_min, in.c_max);
    PetscCheck(in.K_tr >= 0.0 && in.K_tr <= 0.05 && in.k_m >= 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "-bond_Ktr %g must be in [0, 0.05] and -bond_km %g >= 0 (MC2010 Eq. 6.1-6)", in.K_tr, in.k_m);
    const double phi_mm = in.phi / MM, eta2 = good ? 1.0 : 0.7;
    tau_split = eta2 * 6.5 * std::pow(fcm / 25.0, 0.25) * std::pow(25.0 / phi_mm, 0.2) *
                (std::pow(in.c_min / in.phi, 0.33) * std::pow(in.c_max / in.c_min, 0.1) + in.k_m * in.K_tr) * MPA;
    if (tau_split >= tau_max) {
      PetscCall(PetscInfo(NULL, "MC2010 bond: tau_bu,split %g >= tau_max %g Pa, pull-out governs\n", tau_split, tau_max));
      splitting = false;
    }
  }
  double s[4], tau[4], p[4];
  int n = 0;
  if (!splitting) {
    PetscCheck(in.c_clear > s2_po, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "-bond_rib_clear_spacing %g m must exceed s2 = %g m (MC2010 Table 6.1-1: s3 = clear rib spacing)", in.c_clear, s2_po);
    s[0] = 0.0, tau[0] = 0.0, p[0] = 1.0;
    s[1] = s1_po, tau[1] = tau_max, p[1] = alpha;
    s[2] = s2_po, tau[2] = tau_max, p[2] = 1.0;
    s[3] = in.c_clear, tau[3] = 0.4 * tau_max, p[3] = 1.0;
    n = 4;
  } else {
    const double s1 = s1_po * std::pow(tau_split / tau_max, 1.0 / alpha); // s2 = s1
    const bool stirrups = in.confinement == BOND_STIRRUPS;
    const double s3 = stirrups ? 0.5 * in.c_clear : 1.2 * s1;
    PetscCheck(s3 > s1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "MC2010 splitting with stirrups: s3 = 0.5 -bond_rib_clear_spacing = %g m must exceed s1 = %g m", s3, s1);
    s[0] = 0.0, tau[0] = 0.0, p[0] = 1.0;
    s[1] = s1, tau[1] = tau_split, p[1] = alpha;
    s[2] = s3, tau[2] = stirrups ? 0.4 * tau_split : 0.0, p[2] = 1.0;
    n = 3;
  }
  PetscCall(BondLawFromTable(n, s, tau, p, k_unload, gap_factor, law));
  PetscFunctionReturn(0);
}

PetscErrorCode BondLawSetFromOptions(MPI_Comm comm, const char prefix[], double fcm, double phi, BondLaw *law)
{
  const char *const laws[] = {"mc2010", "table", "BondLawType", "BOND_LAW_", nullptr};
  const char *const conds[] = {"good", "other", "BondCondition", "BOND_", nullptr};
  const char *const modes[] = {"pullout", "splitting", "BondFailureMode", "BOND_", nullptr};
  const char *const confs[] = {"unconfined", "stirrups", "BondConfinement", "BOND_", nullptr};
  PetscEnum which = (PetscEnum)0;
  BondMC2010Input in;
  std::memset(&in, 0, sizeof(in));
  in.fcm = fcm, in.phi = phi, in.condition = BOND_GOOD, in.mode = BOND_PULLOUT, in.confinement = BOND_STIRRUPS;
  double k_unload = BOND_K_UNLOAD_DEFAULT, gap = 1.0;
  // The table has no default (the MC2010 law is used unless -bond_law table):
  // -help shows the first entry, so the arrays start defined (0 for slips and
  // stresses, 1 for the exponents, the value used where none is given).
  double ts[BOND_TABLE_MAX], tt[BOND_TABLE_MAX], tp[BOND_TABLE_MAX];
  for (int i = 0; i < BOND_TABLE_MAX; ++i) ts[i] = tt[i] = 0.0, tp[i] = 1.0;
  PetscInt ns = BOND_TABLE_MAX, nt = BOND_TABLE_MAX, np = BOND_TABLE_MAX;
  PetscBool has_s = PETSC_FALSE, has_t = PETSC_FALSE, has_p = PETSC_FALSE;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, prefix, "Bar-concrete bond-slip law", "Bond");
  PetscCall(PetscOptionsEnum("-bond_law", "Bond envelope: fib MC2010 from f'c, or a table", "", laws, which, &which, nullptr));
  PetscCall(PetscOptionsEnum("-bond_condition", "MC2010 bond condition", "", conds, (PetscEnum)in.condition, (PetscEnum *)&in.condition, nullptr));
  PetscCall(PetscOptionsEnum("-bond_failure", "MC2010 failure mode", "", modes, (PetscEnum)in.mode, (PetscEnum *)&in.mode, nullptr));
  PetscCall(PetscOptionsEnum("-bond_confinement", "MC2010 splitting confinement", "", confs, (PetscEnum)in.confinement,
                             (PetscEnum *)&in.confinement, nullptr));
  PetscCall(PetscOptionsReal("-bond_rib_clear_spacing", "Clear distance between bar ribs (m): MC2010 s3", "", in.c_clear, &in.c_clear, nullptr));
  PetscCall(PetscOptionsReal("-bond_cover_min", "MC2010 c_min (m), splitting", "", in.c_min, &in.c_min, nullptr));
  PetscCall(PetscOptionsReal("-bond_cover_max", "MC2010 c_max (m), splitting", "", in.c_max, &in.c_max, nullptr));
  PetscCall(PetscOptionsReal("-bond_km", "MC2010 k_m, splitting", "", in.k_m, &in.k_m, nullptr));
  PetscCall(PetscOptionsReal("-bond_Ktr", "MC2010 K_tr, splitting", "", in.K_tr, &in.K_tr, nullptr));
  PetscCall(PetscOptionsRealArray("-bond_table_slip", "Tabulated envelope: slips (m); none by default, needed with -bond_law table", "",
                                   ts, &ns, &has_s));
  PetscCall(PetscOptionsRealArray("-bond_table_tau", "Tabulated envelope: bond stresses (Pa); none by default, needed with -bond_law table",
                                   "", tt, &nt, &has_t));
  PetscCall(PetscOptionsRealArray("-bond_table_exponent", "Tabulated envelope: segment shape exponents; 1 for every segment by default", "",
                                   tp, &np, &has_p));
  PetscCall(PetscOptionsReal("-bond_unload_stiffness", "Unload/reload stiffness (Pa/m)", "", k_unload, &k_unload, nullptr));
  PetscCall(PetscOptionsReal("-bond_gap_friction", "Gap friction, fraction of the residual bond stress", "", gap, &gap, nullptr));
  PetscOptionsEnd();
  if (which == 0) {
    PetscCall(BondLawMC2010(in, k_unload, gap, law));
  } else {
    PetscCheck(has_s && has_t, comm, PETSC_ERR_USER_INPUT, "-bond_law table needs -bond_table_slip and -bond_table_tau");
    PetscCheck(ns == nt, comm, PETSC_ERR_USER_INPUT, "-bond_table_slip has %d values but -bond_table_tau %d", (int)ns, (int)nt);
    PetscCheck(!has_p || np == ns, comm, PETSC_ERR_USER_INPUT, "-bond_table_exponent has %d values, expected %d", (int)np, (int)ns);
    PetscCall(BondLawFromTable((int)ns, ts, tt, has_p ? tp : nullptr, k_unload, gap, law));
  }
  PetscFunctionReturn(0);
}

void BondParamsInit(BondParams *par)
{
  std::memset(par, 0, sizeof(*par));
  par->tie = BOND_TIE_MASS;
  par->point = BOND_POINT_FIXED;
  par->tie_scale = 0.1; // as the contact's mass form (LS-DYNA SOFSCL default)
  par->tie_k_area = 0.0;
  par->tie_damping = 0.0;
}

void BondParamsSize(double dt_ref, int kernel, double h, BondParams *par)
{
  par->dt_ref = dt_ref;
  par->kernel = kernel;
  par->h = h;
}

PetscErrorCode BondParamsDefault(double dt_ref, int kernel, double h, BondParams *par)
{
  PetscFunctionBeginUser;
  BondParamsInit(par);
  BondParamsSize(dt_ref, kernel, h, par);
  PetscFunctionReturn(0);
}

PetscErrorCode BondParamsSetFromOptions(MPI_Comm comm, const char prefix[], BondParams *par)
{
  const char *const ties[] = {"mass", "area", "BondTieType", "BOND_TIE_", nullptr};
  const char *const points[] = {"fixed", "intact", "BondPointType", "BOND_POINT_", nullptr};
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, prefix, "Bar-concrete bond: transverse tie", "Bond");
  PetscCall(PetscOptionsEnum("-bond_tie", "Tie stiffness: mass (0.5 s m*/dt^2) or area (k A_a)", "", ties, (PetscEnum)par->tie,
                             (PetscEnum *)&par->tie, nullptr));
  PetscCall(PetscOptionsReal("-bond_tie_scale", "Tie penalty scale s (mass form)", "", par->tie_scale, &par->tie_scale, nullptr));
  PetscCall(PetscOptionsReal("-bond_tie_stiffness", "Tie stiffness per bond area (Pa/m, area form)", "", par->tie_k_area,
                             &par->tie_k_area, nullptr));
  PetscCall(PetscOptionsReal("-bond_tie_damping", "Tie damping, fraction of critical", "", par->tie_damping, &par->tie_damping, nullptr));
  PetscCall(PetscOptionsEnum("-bond_concrete_point",
                             "Concrete point of a bar node: fixed (all stencil particles) or intact (the particles not failed, displacement "
                             "integrated from their mean velocity)",
                             "", points, (PetscEnum)par->point, (PetscEnum *)&par->point, nullptr));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

static PetscErrorCode BondParamsCheck(const BondParams &par)
{
  PetscFunctionBeginUser;
  PetscCheck(par.tie == BOND_TIE_MASS || par.tie == BOND_TIE_AREA, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bond_tie must be mass or area");
  PetscCheck(par.point == BOND_POINT_FIXED || par.point == BOND_POINT_INTACT, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-bond_concrete_point must be fixed or intact");
  PetscCheck(par.tie != BOND_TIE_MASS || (par.tie_scale > 0.0 && par.tie_scale < 4.0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-bond_tie_scale %g must be in (0, 4) (tie stability, omega dt <= sqrt(s) < 2)", par.tie_scale);
  PetscCheck(par.tie != BOND_TIE_MASS || par.dt_ref > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-bond_tie mass needs the run's time step (> 0), got %g", par.dt_ref);
  PetscCheck(par.tie != BOND_TIE_AREA || par.tie_k_area > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-bond_tie area needs -bond_tie_stiffness > 0 Pa/m, got %g", par.tie_k_area);
  PetscCheck(par.tie_damping >= 0.0 && par.tie_damping <= 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-bond_tie_damping %g must be in [0, 1]", par.tie_damping);
  PetscCheck(par.h > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "bond: smoothing length h %g must be > 0 (-sph_h_factor)", par.h);
  PetscFunctionReturn(0);
}

PetscErrorCode BondInitNodes(BondInterface *bi, const FemBody &bar, int nb, const int node[], const double tangent[], const double area[])
{
  PetscFunctionBeginUser;
  bi->nb = nb;
  bi->node.assign(node, node + nb);
  bi->area.assign(area, area + nb);
  bi->t.resize(3 * (size_t)nb);
  bi->hist.assign(nb, BondHist{0.0, 0.0, 0.0, 0.0, 0.0, {0.0, 0.0, 0.0}});
  bi->keep_w.assign(nb, 1.0);
  bi->F.assign(3 * (size_t)nb, 0.0);
  bi->k_perp.resize(nb);
  bi->c_perp.resize(nb);
  for (int a = 0; a < nb; ++a) {
    PetscCheck(node[a] >= 0 && node[a] < bar.nn, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "bond node %d: index %d outside [0, %d)", a,
               node[a], bar.nn);
    PetscCheck(area[a] > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "bond node %d: bond area %g must be > 0 m^2", a, area[a]);
  }
  PetscCall(BondSetTangents(bi, tangent));
  PetscFunctionReturn(0);
}

void BondBuildStencils(BondInterface *bi, const FemBody &bar, const double *x0, int np)
{
  const double h = bi->par.h, rs = SphKernelSupport(h);
  bi->nbr_start.assign(1, 0);
  bi->nbr.clear();
  bi->w.clear();
  // Cell grid over the particles' reference positions, cells at least 2h wide,
  // coarsened if they would far outnumber the particles.
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (int j = 0; j < np; ++j)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], x0[3 * (size_t)j + d]), hi[d] = std::max(hi[d], x0[3 * (size_t)j + d]);
  int nc[3] = {1, 1, 1};
  double cs = rs;
  if (np > 0)
    for (;;) {
      double ncell = 1.0;
      for (int d = 0; d < 3; ++d) ncell *= (nc[d] = std::max(1, (int)std::ceil((hi[d] - lo[d]) / cs)));
      if (ncell <= 8.0 * np + 4096.0) break;
      cs *= 1.5;
    }
  auto cidx = [&](double x, int d) { return std::min(nc[d] - 1, std::max(0, (int)std::floor((x - lo[d]) / cs))); };
  const size_t ncell = (size_t)nc[0] * nc[1] * nc[2];
  std::vector<int> cstart(ncell + 1, 0), items(np), cell_of(np);
  for (int j = 0; j < np; ++j) {
    const double *x = x0 + 3 * (size_t)j;
    cell_of[j] = (cidx(x[2], 2) * nc[1] + cidx(x[1], 1)) * nc[0] + cidx(x[0], 0);
    cstart[cell_of[j] + 1]++;
  }
  for (size_t c = 0; c < ncell; ++c) cstart[c + 1] += cstart[c];
  {
    std::vector<int> fill(cstart.begin(), cstart.end() - 1);
    for (int j = 0; j < np; ++j) items[fill[cell_of[j]]++] = j;
  }
  for (int a = 0; a < bi->nb; ++a) {
    const double *X = bar.X0 + 3 * (size_t)bi->node[a];
    if (np > 0) {
      // Cells within one support radius (cells are >= rs wide).
      int c0[3], c1[3];
      for (int d = 0; d < 3; ++d) c0[d] = cidx(X[d] - rs, d), c1[d] = cidx(X[d] + rs, d);
      for (int k = c0[2]; k <= c1[2]; ++k)
        for (int j = c0[1]; j <= c1[1]; ++j)
          for (int i = c0[0]; i <= c1[0]; ++i) {
            const size_t c = ((size_t)k * nc[1] + j) * nc[0] + i;
            for (int t = cstart[c]; t < cstart[c + 1]; ++t) {
              const int pj = items[t];
              const double *x = x0 + 3 * (size_t)pj;
              const double dx[3] = {x[0] - X[0], x[1] - X[1], x[2] - X[2]};
              const double W = SphKernelW(bi->par.kernel, Vec3Norm(dx), h);
              if (W <= 0.0) continue;
              bi->nbr.push_back(pj);
              bi->w.push_back(W);
            }
          }
    }
    bi->nbr_start.push_back((int)bi->nbr.size());
  }
}

PetscErrorCode BondSetup(const BondLaw &law, const BondParams &par, const FemBody &bar, int nb, const int node[], const double tangent[],
                         const double area[], const SphParticles &P, int np_use, BondInterface *bi, const BondStencilSum *split)
{
  PetscFunctionBeginUser;
  PetscCall(BondParamsCheck(par));
  PetscCheck(law.n >= 1 && law.n <= BOND_TABLE_MAX && law.k_unload > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "bond law not initialised (use BondLawMC2010 or BondLawFromTable)");
  PetscCheck(np_use >= 0 && np_use <= P.n_total, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "bond: np_use %d outside [0, %d]", np_use, P.n_total);
  bi->law = law;
  bi->par = par;
  PetscCall(BondInitNodes(bi, bar, nb, node, tangent, area));

  BondBuildStencils(bi, bar, P.x0, np_use);
  const double rs = SphKernelSupport(par.h);
  // Per node: the Shepard sum of the raw weights [0, nb), then the inverse
  // concrete mass [nb, 2 nb), each summed over the parts of a split stencil.
  std::vector<double> sums(2 * (size_t)nb, 0.0);
  for (int a = 0; a < nb; ++a)
    for (int i = bi->nbr_start[a]; i < bi->nbr_start[a + 1]; ++i) sums[a] += bi->w[i];
  if (split) PetscCall(split->sum(split->ctx, sums.data(), nb));
  bi->w_norm.assign(sums.begin(), sums.begin() + nb);
  for (int a = 0; a < nb; ++a) {
    const int first = bi->nbr_start[a], nn = bi->nbr_start[a + 1] - first;
    const double *X = bar.X0 + 3 * (size_t)node[a];
    PetscCheck(sums[a] > 0.0, split ? split->comm : PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "bond: bar node %d (node %d at %g %g %g m) has no concrete particle within 2h = %g m; check the cover and -sph_h_factor", a,
               node[a], X[0], X[1], X[2], rs);
    for (int i = first; i < first + nn; ++i) bi->w[i] /= sums[a];
    sums[nb + a] = BondConcreteInvMass(nn, &bi->nbr[first], &bi->w[first], P.mass);
  }
  if (split) PetscCall(split->sum(split->ctx, sums.data() + nb, nb));
  for (int a = 0; a < nb; ++a) {
    // Tie stiffness and damping from the masses of the node and the concrete point.
    const double m_c = 1.0 / sums[nb + a];
    const bool fixed = bar.fixed && (bar.fixed[node[a]] & FIX_ALL) == FIX_ALL;
    const double m_a = fixed ? -1.0 : FemNodePhysicalMass(bar, node[a]); // mass scaling: the physical mass (fem_mass_scaling.hpp)
    const double k = BondTieStiffness(par, m_a, m_c, area[a]);
    const double m_red = m_a > 0.0 ? m_a * m_c / (m_a + m_c) : m_c;
    bi->k_perp[a] = k;
    bi->c_perp[a] = 2.0 * par.tie_damping * std::sqrt(k * m_red);
  }
  PetscFunctionReturn(0);
}

void BondRestencil(BondInterface *bi, const FemBody &bar, const double *x0, int np)
{
  BondBuildStencils(bi, bar, x0, np);
  // The same weights as at set-up: W(|x0_j - X0_a|) / (the Shepard sum then).
  for (int a = 0; a < bi->nb; ++a)
    for (int k = bi->nbr_start[a]; k < bi->nbr_start[a + 1]; ++k) bi->w[k] /= bi->w_norm[a];
}

PetscErrorCode BondSetTangents(BondInterface *bi, const double tangent[])
{
  PetscFunctionBeginUser;
  for (int a = 0; a < bi->nb; ++a) {
    const double *t = tangent + 3 * (size_t)a;
    const double l = Vec3Norm(t);
    PetscCheck(l > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "bond node %d: bar tangent has zero length", a);
    for (int d = 0; d < 3; ++d) bi->t[3 * (size_t)a + d] = t[d] / l;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode BondRenumberParticles(BondInterface *bi, int n_old, const int new_of_old[])
{
  PetscFunctionBeginUser;
  for (int &j : bi->nbr) {
    PetscCheck(j >= 0 && j < n_old, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "bond: particle %d outside the old numbering [0, %d)", j, n_old);
    j = new_of_old[j];
  }
  PetscFunctionReturn(0);
}

void BondApplyNode(BondInterface *bi, int a, const double *uv, double dts_drift, SphParticles &P, FemBody &bar, BondResult *res)
{
  const int n = bi->node[a], j0 = bi->nbr_start[a], nn = bi->nbr_start[a + 1] - j0;
  const int *nbr = &bi->nbr[j0];
  const double *w = &bi->w[j0];
  const int point = bi->par.point;
  double u_c[3], v_c[3], k = bi->k_perp[a], c = bi->c_perp[a], W = 1.0;
  BondNodeForce out;
  if (point == BOND_POINT_INTACT) {
    if (!BondIntactPoint(bi->par, uv, dts_drift, bi->k_perp[a], bi->c_perp[a], &bi->hist[a], u_c, v_c, &k, &c, &W)) {
      bi->keep_w[a] = W; // released: a free node (no force, its history kept)
      for (int d = 0; d < 3; ++d) bi->F[3 * (size_t)a + d] = 0.0;
      return;
    }
  } else
    for (int d = 0; d < 3; ++d) u_c[d] = uv[d], v_c[d] = uv[3 + d];
  bi->keep_w[a] = W;
  res->status |= BondNodeForceAt(bi->law, n, bar.x, bar.X0, bar.v, u_c, v_c, &bi->t[3 * (size_t)a], bi->area[a], k, c, &bi->hist[a], &out);
  for (int d = 0; d < 3; ++d) {
    bar.f[3 * n + d] += out.F[d];
    res->force_on_bar[d] += out.F[d];
    bi->F[3 * (size_t)a + d] = out.F[d];
  }
  for (int i = 0; i < nn; ++i) {
    const double wi = point == BOND_POINT_INTACT ? BondEntryWeight(point, w[i], P.failed[nbr[i]], W) : w[i];
    for (int d = 0; d < 3; ++d) P.fext[3 * (size_t)nbr[i] + d] -= wi * out.F[d];
  }
  res->power += out.power;
  res->e_tie += out.e_tie;
  res->work_axial += bi->area[a] * bi->hist[a].work;
  res->slip_max = std::max(res->slip_max, std::fabs(out.slip));
}

// The host loops below form the sums of BondConcreteMotion (bond_kern.hpp)
// term for term, in its order, from the particle displacements x - x0 taken
// once per particle instead of once per stencil entry (the same differences:
// identical results, fewer loads; a particle is in ~25 stencils).
namespace {
void ParticleDisplacements(const SphParticles &P, std::vector<double> &u)
{
  u.resize(3 * (size_t)P.n_total);
  for (size_t k = 0; k < 3 * (size_t)P.n_total; ++k) u[k] = P.x[k] - P.x0[k];
}

void ConcreteMotion(int nnb, const int *nbr, const double *w, const double *pu, const double *pv, double u_c[3], double v_c[3])
{
  for (int d = 0; d < 3; ++d) u_c[d] = v_c[d] = 0.0;
  for (int i = 0; i < nnb; ++i) {
    const int j = nbr[i];
    for (int d = 0; d < 3; ++d) {
      u_c[d] += w[i] * pu[3 * j + d];
      v_c[d] += w[i] * pv[3 * j + d];
    }
  }
}

} // namespace

void BondConcreteVelocity(const BondInterface &bi, int a, const SphParticles &P, double v_c[3])
{
  const int j0 = bi.nbr_start[a], nn = bi.nbr_start[a + 1] - j0;
  BondConcreteVelocityAt(bi.par.point, nn, &bi.nbr[j0], &bi.w[j0], P.failed, bi.keep_w[a], P.v, v_c);
}

PetscErrorCode BondApply(BondInterface *bi, SphParticles &P, FemBody &bar, BondResult *res, double dts_drift)
{
  PetscFunctionBeginUser;
  std::memset(res, 0, sizeof(*res));
  const bool intact = bi->par.point == BOND_POINT_INTACT;
  if (!intact) ParticleDisplacements(P, bi->u_work);
  for (int a = 0; a < bi->nb; ++a) {
    const int j0 = bi->nbr_start[a], nn = bi->nbr_start[a + 1] - j0;
    double uv[BOND_MOTION_SIZE];
    if (intact) BondIntactSums(nn, &bi->nbr[j0], &bi->w[j0], P.failed, P.mass, P.v, uv);
    else ConcreteMotion(nn, &bi->nbr[j0], &bi->w[j0], bi->u_work.data(), P.v, uv, uv + 3);
    BondApplyNode(bi, a, uv, dts_drift, P, bar, res);
  }
  PetscFunctionReturn(0);
}

void BondMotionAll(const BondInterface &bi, const SphParticles &P, double *uv)
{
  const bool intact = bi.par.point == BOND_POINT_INTACT;
  for (int a = 0; a < bi.nb; ++a) {
    const int j0 = bi.nbr_start[a], nn = bi.nbr_start[a + 1] - j0;
    double *o = uv + BOND_MOTION_SIZE * (size_t)a;
    if (intact) BondIntactSums(nn, &bi.nbr[j0], &bi.w[j0], P.failed, P.mass, P.v, o);
    else BondConcreteMotion(nn, &bi.nbr[j0], &bi.w[j0], P.x, P.x0, P.v, o, o + 3);
  }
}

void BondApplyMotion(BondInterface *bi, const double *uv, double dts_drift, SphParticles &P, FemBody &bar, BondResult *res)
{
  std::memset(res, 0, sizeof(*res));
  for (int a = 0; a < bi->nb; ++a) BondApplyNode(bi, a, uv + BOND_MOTION_SIZE * (size_t)a, dts_drift, P, bar, res);
}

PetscErrorCode BondWorkIncrement(const BondInterface &bi, const SphParticles &P, const FemBody &bar, double dt, double *dW)
{
  PetscFunctionBeginUser;
  double wsum = 0.0;
  for (int a = 0; a < bi.nb; ++a) {
    double v_c[3];
    BondConcreteVelocity(bi, a, P, v_c);
    BondNodeWorkAdd(&bi.F[3 * (size_t)a], bar.v + 3 * bi.node[a], v_c, 1.0, &wsum);
  }
  *dW = wsum * dt;
  PetscFunctionReturn(0);
}

PetscErrorCode BondStableDt(const BondInterface &bi, const SphParticles &P, const FemBody &bar, double *dt)
{
  PetscFunctionBeginUser;
  // Each node: spring of stiffness <= k = max(k_u A_a, k_perp) between the
  // node and the concrete point, c = (1, -w_aj), |c|_1 = 2: Gershgorin rows
  // 2 k / m_a for the node and sum_a 2 k w_aj / m_j for particle j.
  std::vector<double> prow(P.n_total, 0.0);
  double w2 = 0.0;
  for (int a = 0; a < bi.nb; ++a) {
    const int n = bi.node[a], j0 = bi.nbr_start[a], nn = bi.nbr_start[a + 1] - j0;
    const double k = std::max(bi.law.k_unload * bi.area[a], bi.k_perp[a]);
    const bool fixed = bar.fixed && (bar.fixed[n] & FIX_ALL) == FIX_ALL;
    const double c1 = fixed ? 1.0 : 2.0;
    if (!fixed) w2 = std::max(w2, 2.0 * k / bar.mass[n]);
    for (int i = 0; i < nn; ++i) prow[bi.nbr[j0 + i]] += c1 * k * bi.w[j0 + i];
  }
  for (int j = 0; j < P.n_total; ++j)
    if (prow[j] > 0.0) w2 = std::max(w2, prow[j] / P.mass[j]);
  const double z = bi.par.tie_damping;
  *dt = w2 > 0.0 ? 2.0 / std::sqrt(w2) * (std::sqrt(1.0 + z * z) - z) : 1e300;
  PetscFunctionReturn(0);
}
