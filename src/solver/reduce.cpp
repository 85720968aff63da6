// What the solver sums over ranks (with the parallel layer's primitives,
// parallel/par_comm.hpp): node forces on the replicated bodies (interface
// and the partial internal forces of each rank's elements), energies, the
// contact springs' stable step; the element split itself and the gathering
// of the element states; the MPI cost report (see halo.hpp).
#include <algorithm>
#include <cmath>

#include "solver/halo.hpp"
#include "solver/solver.hpp"

PetscErrorCode SolverReduceBodyForces(Solver *s)
{
  ParComm &m = s->mpi;
  PetscFunctionBeginUser;
  if (m.size == 1) PetscFunctionReturn(0);
  const double t0 = ParWall();
  // One message for all bodies: node forces (gravity counted on rank 0 only,
  // contact on the rank owning the particle) and the interface sums.
  std::vector<double> buf;
  for (const BodyState &b : s->bodies) {
    buf.insert(buf.end(), b.f.begin(), b.f.end());
    buf.insert(buf.end(), b.interface_force, b.interface_force + 3);
  }
  // The bond's concrete motion at the bar nodes, when the last work
  // increment left it for this step (bond_dist.cpp), goes in the same message:
  // one allreduce a step instead of two.
  BondInterface &bi = s->bond;
  const bool motion = s->has_bond && bi.motion_step == s->step && bi.motion.size() == BOND_MOTION_SIZE * (size_t)bi.nb;
  if (motion) buf.insert(buf.end(), bi.motion.begin(), bi.motion.end());
  PetscCall(ParSum(m, buf.data(), (int)buf.size()));
  size_t k = 0;
  for (BodyState &b : s->bodies) {
    for (double &f : b.f) f = buf[k++];
    for (int d = 0; d < 3; ++d) b.interface_force[d] = buf[k++];
  }
  if (motion) {
    for (double &u : bi.motion) u = buf[k++];
    bi.motion_summed = true;
  }
  m.t_body_reduce += ParWall() - t0;
  PetscFunctionReturn(0);
}

void SolverBodyOwnership(Solver *s)
{
  const ParComm &m = s->mpi;
  const bool split = s->set.backend != SOLVER_BACKEND_CUDA;
  for (BodyState &b : s->bodies) {
    if (split) ParOwnRange(m, b.fb.ne, &b.own_begin, &b.own_end);
    else b.own_begin = 0, b.own_end = m.rank == 0 ? (int)b.fb.ne : 0;
  }
}

PetscErrorCode SolverSyncBodyElements(Solver *s)
{
  PetscFunctionBeginUser;
  if (s->mpi.size == 1 || s->set.backend == SOLVER_BACKEND_CUDA) PetscFunctionReturn(0);
  const double t0 = ParWall();
  // Each element's state from the rank that steps it.
  std::vector<ParShare> shares;
  for (BodyState &b : s->bodies)
    for (std::vector<double> *a : {&b.stress, &b.eps_p, &b.hg, &b.work})
      if (!a->empty()) shares.push_back({a, a->size() / (size_t)b.fb.ne, b.own_begin, b.own_end});
  PetscCall(ParGatherShares(s->mpi, shares));
  s->mpi.t_body_reduce += ParWall() - t0;
  PetscFunctionReturn(0);
}

PetscErrorCode SolverEnergiesGlobal(const Solver *s, Energies *e)
{
  PetscFunctionBeginUser;
  *e = s->e;
  if (s->mpi.size == 1) PetscFunctionReturn(0);
  double a[7] = {e->internal, e->hourglass, e->av, e->as, e->contact, e->bond, e->external};
  PetscCall(ParSum(s->mpi, a, 7));
  e->internal = a[0], e->hourglass = a[1], e->av = a[2], e->as = a[3], e->contact = a[4], e->bond = a[5], e->external = a[6];
  PetscFunctionReturn(0);
}

PetscErrorCode SolverContactStableDt(const Solver *s, const ContactInterface &ci, const SphParticles &P, const FemBody &B, double *dt)
{
  PetscFunctionBeginUser;
  if (s->mpi.size == 1) {
    PetscCall(ContactStableDt(ci, P, B, dt));
    PetscFunctionReturn(0);
  }
  // ContactStableDt's Gershgorin bound, with the node rows (pairs on every
  // rank) summed before the maximum: the one-rank value.
  std::vector<double> node_row;
  double w2;
  ContactStableDtRows(ci, P, B, node_row, &w2);
  PetscCall(ParSum(s->mpi, node_row.data(), B.nn));
  *dt = ContactStableDtFromRows(ci, B, node_row, w2);
  PetscCall(ParMin(s->mpi, dt, 1));
  PetscFunctionReturn(0);
}

PetscErrorCode SolverMpiReport(Solver *s, double wall)
{
  const ParComm &m = s->mpi;
  PetscFunctionBeginUser;
  if (m.size == 1 || s->step == 0) PetscFunctionReturn(0);
  // Largest over ranks (the slowest rank sets the pace).
  double t[4] = {m.t_halo, m.t_body_reduce, m.t_bond_reduce, m.t_migrate};
  PetscCall(ParMax(m, t, 4));
  int n[2] = {s->np, s->np};
  PetscCall(ParMin(m, &n[0], 1));
  PetscCall(ParMax(m, &n[1], 1));
  const double per = 1e6 / (double)s->step;
  PetscCall(PetscPrintf(m.comm,
                        "rcimpact: MPI %d ranks: %.1f us/step; ghost exchange %.1f us/step, body-force allreduce %.1f us/step (%.2f%% of "
                        "the step), bond allreduce %.1f us/step, %lld migrations (%lld particles, %.1f us/step); owned particles %d..%d\n",
                        m.size, wall * per, t[0] * per, t[1] * per, 100.0 * t[1] / wall, t[2] * per, m.n_migrations, m.n_migrated,
                        t[3] * per, n[0], n[1]));
  PetscFunctionReturn(0);
}
