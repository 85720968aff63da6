// Sums over ranks: node forces on the replicated bodies (interface and the
// partial internal forces of each rank's elements), energies, the contact
// springs' stable step; the element split itself and the gathering of the
// element states; the MPI cost report (see halo.hpp).
#include <petsctime.h>

#include <algorithm>
#include <cmath>

#include "solver/halo.hpp"
#include "solver/solver.hpp"

namespace
{
double Wall()
{
  PetscLogDouble t;
  PetscTime(&t);
  return t;
}
} // namespace

PetscErrorCode SolverReduceBodyForces(Solver *s)
{
  SolverMpi &m = s->mpi;
  PetscFunctionBeginUser;
  if (m.size == 1) PetscFunctionReturn(0);
  const double t0 = Wall();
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
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, buf.data(), (int)buf.size(), MPI_DOUBLE, MPI_SUM, m.comm));
  size_t k = 0;
  for (BodyState &b : s->bodies) {
    for (double &f : b.f) f = buf[k++];
    for (int d = 0; d < 3; ++d) b.interface_force[d] = buf[k++];
  }
  if (motion) {
    for (double &u : bi.motion) u = buf[k++];
    bi.motion_summed = true;
  }
  m.t_body_reduce += Wall() - t0;
  PetscFunctionReturn(0);
}

void SolverBodyOwnership(Solver *s)
{
  const SolverMpi &m = s->mpi;
  const bool split = s->set.backend != SOLVER_BACKEND_CUDA;
  for (BodyState &b : s->bodies) {
    const long long ne = b.fb.ne;
    b.own_begin = split ? (int)(ne * m.rank / m.size) : 0;
    b.own_end = split ? (int)(ne * (m.rank + 1) / m.size) : (m.rank == 0 ? (int)ne : 0);
  }
}

PetscErrorCode SolverSyncBodyElements(Solver *s)
{
  PetscFunctionBeginUser;
  if (s->mpi.size == 1 || s->set.backend == SOLVER_BACKEND_CUDA) PetscFunctionReturn(0);
  const double t0 = Wall();
  // The owners' values, zeros elsewhere, summed: one message for all bodies.
  std::vector<double> buf;
  for (const BodyState &b : s->bodies) {
    const std::vector<double> *arr[] = {&b.stress, &b.eps_p, &b.hg, &b.work};
    for (const std::vector<double> *a : arr) {
      if (a->empty()) continue;
      const size_t per = a->size() / (size_t)b.fb.ne, k0 = buf.size();
      buf.resize(k0 + a->size(), 0.0);
      std::copy(a->begin() + per * b.own_begin, a->begin() + per * b.own_end, buf.begin() + k0 + per * b.own_begin);
    }
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, buf.data(), (int)buf.size(), MPI_DOUBLE, MPI_SUM, s->mpi.comm));
  size_t k = 0;
  for (BodyState &b : s->bodies) {
    std::vector<double> *arr[] = {&b.stress, &b.eps_p, &b.hg, &b.work};
    for (std::vector<double> *a : arr) {
      std::copy(buf.begin() + k, buf.begin() + k + a->size(), a->begin());
      k += a->size();
    }
  }
  s->mpi.t_body_reduce += Wall() - t0;
  PetscFunctionReturn(0);
}

PetscErrorCode SolverEnergiesGlobal(const Solver *s, Energies *e)
{
  PetscFunctionBeginUser;
  *e = s->e;
  if (s->mpi.size == 1) PetscFunctionReturn(0);
  double a[7] = {e->internal, e->hourglass, e->av, e->as, e->contact, e->bond, e->external};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, a, 7, MPI_DOUBLE, MPI_SUM, s->mpi.comm));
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
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, node_row.data(), B.nn, MPI_DOUBLE, MPI_SUM, s->mpi.comm));
  *dt = ContactStableDtFromRows(ci, B, node_row, w2);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, dt, 1, MPI_DOUBLE, MPI_MIN, s->mpi.comm));
  PetscFunctionReturn(0);
}

PetscErrorCode SolverMpiReport(Solver *s, double wall)
{
  const SolverMpi &m = s->mpi;
  PetscFunctionBeginUser;
  if (m.size == 1 || s->step == 0) PetscFunctionReturn(0);
  // Largest over ranks (the slowest rank sets the pace).
  double t[4] = {m.t_halo, m.t_body_reduce, m.t_bond_reduce, m.t_migrate};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, t, 4, MPI_DOUBLE, MPI_MAX, m.comm));
  int n[2] = {s->np, s->np};
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n[0], 1, MPI_INT, MPI_MIN, m.comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n[1], 1, MPI_INT, MPI_MAX, m.comm));
  const double per = 1e6 / (double)s->step;
  PetscCall(PetscPrintf(m.comm,
                        "rcimpact: MPI %d ranks: %.1f us/step; ghost exchange %.1f us/step, body-force allreduce %.1f us/step (%.2f%% of "
                        "the step), bond allreduce %.1f us/step, %lld migrations (%lld particles, %.1f us/step); owned particles %d..%d\n",
                        m.size, wall * per, t[0] * per, t[1] * per, 100.0 * t[1] / wall, t[2] * per, m.n_migrations, m.n_migrated,
                        t[3] * per, n[0], n[1]));
  PetscFunctionReturn(0);
}
