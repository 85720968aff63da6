// Bar-concrete bond with the particles split over ranks (see halo.hpp):
// replicated bar nodes and bond history, stencils of owned particles with the
// global Shepard weights, the concrete motion at each node summed over ranks.
#include <petsctime.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "solver/halo.hpp"
#include "solver/solver.hpp"
#include "sph/sph_kernel.hpp"

namespace
{
double Wall()
{
  PetscLogDouble t;
  PetscTime(&t);
  return t;
}

// Stencil of every bar node over the owned particles (raw kernel weights).
void LocalStencils(const Solver *s, const FemBody &bar, BondInterface *bi) { BondBuildStencils(bi, bar, s->x0.data(), s->np); }
} // namespace

PetscErrorCode SolverBondSetup(Solver *s, const BondLaw &law, const BondParams &par, int nb, const int node[], const double tangent[],
                               const double area[])
{
  BondInterface *bi = &s->bond;
  const FemBody &bar = s->bodies[s->model->cage].fb;
  PetscFunctionBeginUser;
  if (s->mpi.size == 1) {
    PetscCall(BondSetup(law, par, bar, nb, node, tangent, area, s->P, s->P.n_owned, bi));
    PetscFunctionReturn(0);
  }
  // BondSetup with no node checks the law and the parameters; the nodes'
  // data follow its rules, with the sums over the stencils taken over ranks.
  PetscCall(BondSetup(law, par, bar, 0, node, tangent, area, s->P, s->P.n_owned, bi));
  PetscCall(BondInitNodes(bi, bar, nb, node, tangent, area));
  LocalStencils(s, bar, bi);
  // Global normalisation and effective concrete mass (sum w^2 / m) per node.
  std::vector<double> sums(2 * (size_t)nb, 0.0);
  for (int a = 0; a < nb; ++a)
    for (int k = bi->nbr_start[a]; k < bi->nbr_start[a + 1]; ++k) sums[a] += bi->w[k];
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums.data(), nb, MPI_DOUBLE, MPI_SUM, s->mpi.comm));
  s->mpi.bond_wsum.assign(sums.begin(), sums.begin() + nb);
  for (int a = 0; a < nb; ++a) {
    const double *X = bar.X0 + 3 * (size_t)node[a];
    PetscCheck(sums[a] > 0.0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
               "bond: bar node %d (node %d at %g %g %g m) has no concrete particle within 2h = %g m; check the cover and -sph_h_factor", a,
               node[a], X[0], X[1], X[2], SphKernelSupport(par.h));
    double inv = 0.0;
    for (int k = bi->nbr_start[a]; k < bi->nbr_start[a + 1]; ++k) {
      bi->w[k] /= sums[a];
      inv += bi->w[k] * bi->w[k] / s->mass[bi->nbr[k]];
    }
    sums[nb + a] = inv;
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums.data() + nb, nb, MPI_DOUBLE, MPI_SUM, s->mpi.comm));
  const int fix_all = FEM_FIX_X | FEM_FIX_Y | FEM_FIX_Z;
  for (int a = 0; a < nb; ++a) {
    const double m_c = 1.0 / sums[nb + a];
    const bool fixed = bar.fixed && (bar.fixed[node[a]] & fix_all) == fix_all;
    const double m_a = fixed ? -1.0 : FemNodePhysicalMass(bar, node[a]); // mass scaling: the physical mass (BondSetup)
    const double k = BondTieStiffness(par, m_a, m_c, area[a]);
    const double m_red = m_a > 0.0 ? m_a * m_c / (m_a + m_c) : m_c;
    bi->k_perp[a] = k;
    bi->c_perp[a] = 2.0 * par.tie_damping * std::sqrt(k * m_red);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SolverBondRestencil(Solver *s)
{
  BondInterface *bi = &s->bond;
  PetscFunctionBeginUser;
  PetscCheck(s->mpi.size > 1 && (int)s->mpi.bond_wsum.size() == bi->nb, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "bond: stencils can only be rebuilt after SolverBondSetup on several ranks");
  LocalStencils(s, s->bodies[s->model->cage].fb, bi);
  bi->motion_step = -1, bi->motion_summed = false; // other stencils
  // The same weights as at setup: W(|x0_j - X0_a|) / (the global sum then).
  for (int a = 0; a < bi->nb; ++a)
    for (int k = bi->nbr_start[a]; k < bi->nbr_start[a + 1]; ++k) bi->w[k] /= s->mpi.bond_wsum[a];
  PetscFunctionReturn(0);
}

// The concrete motion at the nodes is formed once per step: by the work
// increment at the end of a step (x, v are then those of the next step's
// forces) and kept for the next SolverBondApply (bond.motion), or here when
// that did not run (first step, restart, particles changed). The same sums
// either way, to the bit. The intact point's sums are formed here, every
// step: they need the failure flags of this step's stress update.
PetscErrorCode SolverBondApply(Solver *s, BondResult *res)
{
  BondInterface *bi = &s->bond;
  FemBody &bar = s->bodies[s->model->cage].fb;
  SphParticles &P = s->P;
  PetscFunctionBeginUser;
  const int nb = bi->nb;
  std::vector<double> &uv = bi->motion;
  bool summed = bi->motion_summed; // MPI: summed with the body forces (SolverReduceBodyForces)
  if (bi->motion_step != s->step || uv.size() != BOND_MOTION_SIZE * (size_t)nb) {
    uv.resize(BOND_MOTION_SIZE * (size_t)nb);
    BondMotionAll(*bi, P, uv.data()); // MPI: partial sums over this rank's stencil entries
    summed = false;
  }
  bi->motion_step = -1, bi->motion_summed = false;
  if (s->mpi.size > 1 && !summed) {
    const double t0 = Wall();
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, uv.data(), (int)uv.size(), MPI_DOUBLE, MPI_SUM, s->mpi.comm));
    s->mpi.t_bond_reduce += Wall() - t0;
  }
  // MPI: the node forces are the same on every rank (bar.f is already summed
  // over ranks: SolverReduceBodyForces ran before); particles get theirs here.
  // dt_prev moved the particles to x^n (0 before the first step).
  BondApplyMotion(bi, uv.data(), s->dt_prev, P, bar, res);
  PetscFunctionReturn(0);
}

PetscErrorCode SolverBondWorkIncrement(Solver *s, double dt, double *dW)
{
  BondInterface &bi = s->bond;
  const FemBody &bar = s->bodies[s->model->cage].fb;
  PetscFunctionBeginUser;
  // dt sum_a F_a . (v_a - sum_j w_aj v_j); MPI: the node part once (rank 0),
  // the particle part over each rank's own stencil entries.
  const double share = s->mpi.size > 1 ? s->mpi.body_share : 1.0;
  double wsum = 0.0;
  if (bi.par.point == BOND_POINT_INTACT) {
    for (int a = 0; a < bi.nb; ++a) {
      double v_c[3];
      BondConcreteVelocity(bi, a, s->P, v_c);
      BondNodeWorkAdd(&bi.F[3 * (size_t)a], bar.v + 3 * bi.node[a], v_c, share, &wsum);
    }
  } else {
    bi.motion.resize(BOND_MOTION_SIZE * (size_t)bi.nb);
    BondMotionAll(bi, s->P, bi.motion.data());
    bi.motion_step = s->step + 1, bi.motion_summed = false; // for the next step's SolverBondApply
    for (int a = 0; a < bi.nb; ++a)
      BondNodeWorkAdd(&bi.F[3 * (size_t)a], bar.v + 3 * bi.node[a], &bi.motion[BOND_MOTION_SIZE * (size_t)a + 3], share, &wsum);
  }
  *dW = wsum * dt;
  PetscFunctionReturn(0);
}
