// One explicit step and the stable time step.
#include <cmath>

#include "backend/cuda_backend.hpp"
#include "fem/fem_host.hpp"
#include "solver/solver.hpp"
#include "sph/sph_host.hpp"
#include "sph/sph_host_cluster.hpp"
#include "sph/sph_update_kern.hpp"
#include "fem/hex8_kern.hpp"
#include "solver/step_phases.hpp"

PetscErrorCode SolverStableDt(Solver *s, double *dt, std::string *limiter)
{
  PetscFunctionBeginUser;
  // CUDA backend: the particle velocities live on the device (max |v| from its last sync)
  double best = s->set.sph_cfl * (s->cuda ? CudaBackendSphStableDt(s) : SphStableDt(s->sph, s->concrete, s->P));
  *limiter = "concrete particles";
  for (BodyState &b : s->bodies) {
    int e = -1;
    const double d = s->set.cfl * FemStableDt(b.fb, &e);
    if (d < best) best = d, *limiter = b.body->name + " element " + std::to_string(e);
  }
  for (size_t k = 0; k < s->contacts.size(); ++k) {
    double d;
    PetscCall(SolverContactStableDt(s, s->contacts[k], s->P, s->bodies[s->contact_body[k]].fb, &d)); // MPI: node rows summed over ranks
    d *= s->set.cfl;
    if (d < best) best = d, *limiter = "contact with " + s->bodies[s->contact_body[k]].body->name;
  }
  if (s->has_bond) {
    double d;
    PetscCall(BondStableDt(s->bond, s->P, s->bodies[s->model->cage].fb, &d));
    d *= s->set.cfl;
    if (d < best) best = d, *limiter = "bond springs";
  }
  PetscCall(ParMin(s->mpi, &best, 1));
  *dt = best;
  PetscFunctionReturn(0);
}

// Turns kernel status flags into an error naming the place.
static PetscErrorCode CheckStatus(Solver *s, int status, const char *where, int index)
{
  PetscFunctionBeginUser;
  if (!status) PetscFunctionReturn(0);
  const char *what = RcStatusDescription(status); // as the CUDA backend's ReportFailure
  // RC_STATUS_SINGULAR alone (isolated particles fall back to the plain
  // gradient) is not an error.
  if (status == RC_STATUS_SINGULAR) PetscFunctionReturn(0);
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED, "step %lld, t = %.6e s: %s in %s%s%d (status 0x%x)", s->step, s->t, what, where,
          index >= 0 ? " item " : "", index, status);
}

namespace
{
// What the phases of one host step share.
struct HostStep {
  double dt, dts, dtv, g; // dts = t^n - t^{n-1}, dtv the kick (dts + dt)/2
  SphClusterView nb;      // host SIMD pair passes over the cluster lists (sph_host_cluster.hpp)
};

PetscErrorCode PhaseNeighbors(Solver *s, HostStep &h)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_neighbors, 0, 0, 0, 0));
  PetscCall(SolverNeighbors(s)); // MPI: ghost refresh, migration, lists (halo.cpp)
  h.nb = NeighborListGetClusterView(s->nl);
  PetscCall(PetscLogEventEnd(s->ev_neighbors, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode PhaseRates(Solver *s, HostStep &h)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_rates, 0, 0, 0, 0));
  const int status = SphComputeRatesCluster(s->sph, h.nb, s->P, nullptr);
  PetscCall(CheckStatus(s, status, "the SPH rates", -1));
  for (int i = 0; i < s->P.n_owned; ++i) SphDensityUpdate(s->P, i, h.dts); // the stress phase's first step (CUDA: in its kernel)
  PetscCall(PetscLogEventEnd(s->ev_rates, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode PhaseStress(Solver *s, HostStep &h)
{
  SphParticles &P = s->P;
  double pw;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_stress, 0, 0, 0, 0));
  const int status = SphUpdateStress(s->sph, s->concrete, h.dts, s->particle_size, P, &pw);
  PetscCall(CheckStatus(s, status, "the concrete model", -1));
  s->e.internal += h.dts * pw;
  PetscCall(PetscLogEventEnd(s->ev_stress, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

// The interface and external forces start here (before the SPH forces: their power uses fext).
PetscErrorCode PhaseContact(Solver *s, HostStep &h)
{
  PetscFunctionBeginUser;
  std::fill(s->fext.begin(), s->fext.end(), 0.0);
  if (s->external_load) PetscCall(s->external_load(s, s->external_load_ctx)); // tests only
  for (BodyState &b : s->bodies) {
    for (int i = 0; i < b.fb.nn; ++i) {
      b.f[3 * i] = b.f[3 * i + 1] = 0.0;
      // the weight of the physical mass (b.mass is the inertial one, larger under mass scaling: fem_mass_scaling.hpp)
      b.f[3 * i + 2] = -FemNodePhysicalMass(b.fb, i) * h.g * s->mpi.body_share; // MPI: counted once in the sum over ranks
    }
    b.interface_force[0] = b.interface_force[1] = b.interface_force[2] = 0.0;
  }
  PetscCall(PetscLogEventBegin(s->ev_contact, 0, 0, 0, 0));
  for (size_t k = 0; k < s->contacts.size(); ++k) {
    BodyState &b = s->bodies[s->contact_body[k]];
    ContactResult res;
    PetscCall(ContactApply(&s->contacts[k], s->P, b.fb, &res));
    PetscCall(CheckStatus(s, res.status, ("contact with " + b.body->name).c_str(), -1));
    for (int d = 0; d < 3; ++d) b.interface_force[d] += res.force_on_body[d];
  }
  PetscCall(PetscLogEventEnd(s->ev_contact, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

// Hex8 internal forces (stress to t^n; they need only the nodes' x^n and
// v^{n-1/2}). MPI: each rank its share of every body's elements, so the
// partial node forces join the interface forces in the one sum of the reduce phase.
PetscErrorCode PhaseFem(Solver *s, HostStep &h)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_fem, 0, 0, 0, 0));
  for (BodyState &b : s->bodies) {
    double ipw = 0, hpw = 0;
    int bad = -1;
    const int status = FemInternalForceRange(b.fb, b.own_begin, b.own_end, h.dts, &ipw, &hpw, &bad);
    PetscCall(CheckStatus(s, status, (b.body->name + " element").c_str(), bad));
    s->e.internal += h.dts * ipw; // each element on one rank: SolverEnergiesGlobal sums
    s->e.hourglass += h.dts * hpw;
  }
  PetscCall(PetscLogEventEnd(s->ev_fem, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode PhaseReduce(Solver *s, HostStep &)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_reduce, 0, 0, 0, 0));
  PetscCall(SolverReduceBodyForces(s)); // MPI: node forces summed over ranks (reduce.cpp)
  PetscCall(PetscLogEventEnd(s->ev_reduce, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode PhaseBond(Solver *s, HostStep &)
{
  PetscFunctionBeginUser;
  if (!s->has_bond) PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(s->ev_bond, 0, 0, 0, 0));
  BodyState &cage = s->bodies[s->model->cage];
  BondResult res;
  PetscCall(SolverBondApply(s, &res)); // MPI: bond_dist.cpp; BondApply on one rank
  PetscCall(CheckStatus(s, res.status, "the bond", -1));
  for (int d = 0; d < 3; ++d) cage.interface_force[d] += res.force_on_bar[d];
  PetscCall(PetscLogEventEnd(s->ev_bond, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode PhaseMomentum(Solver *s, HostStep &h)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_momentum, 0, 0, 0, 0));
  PetscCall(SolverHaloMomentum(s)); // MPI: ghosts' rho, stress, failed, cs, avf, ainv
  double av_pw = 0, as_pw = 0;
  // With dt_kick the viscosity and artificial-stress powers are the exact work
  // of those forces over the coming kick (they need fext in place: above).
  const int status = SphComputeAccelerationCluster(s->sph, h.nb, h.dtv, s->P, &s->cluster_work, &av_pw, &as_pw);
  PetscCall(CheckStatus(s, status, "the SPH momentum pass", -1));
  s->e.av += h.dtv * av_pw;
  s->e.as += h.dtv * as_pw;
  PetscCall(PetscLogEventEnd(s->ev_momentum, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

// v^{n+1/2}, x^{n+1}; work of gravity F.dx
PetscErrorCode PhaseIntegrate(Solver *s, HostStep &h)
{
  SphParticles &P = s->P;
  const double dt = h.dt, dtv = h.dtv, g = h.g;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_integrate, 0, 0, 0, 0));
  double wg = 0;
  int bad_particle = -1;
  for (int i = 0; i < P.n_owned; ++i) {
    double gw;
    const bool ok = SphParticleLeapfrog(P.mass[i], P.acc + 3 * i, P.fext + 3 * i, g, dt, dtv, P.x + 3 * i, P.v + 3 * i, &gw);
    wg -= gw;
    if (!ok && bad_particle < 0) bad_particle = i;
  }
  PetscCheck(bad_particle < 0, PETSC_COMM_SELF, PETSC_ERR_FP, "step %lld, t = %.6e s: NaN in concrete particle %d (id %.0f, x0 = %g %g %g)",
             s->step, s->t, bad_particle, s->id[bad_particle], s->x0[3 * bad_particle], s->x0[3 * bad_particle + 1],
             s->x0[3 * bad_particle + 2]);
  for (double *r : s->pull_reaction) r[0] = r[1] = r[2] = 0.0;
  for (BodyState &b : s->bodies) {
    for (int i = 0; i < b.fb.nn; ++i) {
      const double im = 1.0 / b.mass[i];
      if (!b.pull_group.empty() && b.pull_group[i] >= 0) {
        // Prescribed motion (a pulled bar end; host backend only): the
        // velocity of its group at mid-step, ramped; the force that imposes
        // it, R = m a - f, and its work R . dx (counted with gravity's as
        // external work).
        const int grp = b.pull_group[i];
        const double ramp = s->model->opt.specimen_pull_ramp, tm = s->t + 0.5 * dt;
        const double r = ramp > 0 && tm < ramp ? tm / ramp : 1.0;
        for (int d = 0; d < 3; ++d) {
          const double vn = r * s->model->pull_velocity[grp][d];
          const double R = b.mass[i] * (vn - b.v[3 * i + d]) / dtv - b.f[3 * i + d];
          s->pull_reaction[grp][d] += R;
          b.v[3 * i + d] = vn;
          b.x[3 * i + d] += dt * vn;
          wg += s->mpi.body_share * R * dt * vn;
        }
        wg -= s->mpi.body_share * FemNodePhysicalMass(b.fb, i) * g * dt * b.v[3 * i + 2];
        continue;
      }
      const bool ok = FemNodeLeapfrog(&b.f[3 * i], b.fixed[i], im, dt, dtv, &b.x[3 * i], &b.v[3 * i]);
      wg -= s->mpi.body_share * FemNodePhysicalMass(b.fb, i) * g * dt * b.v[3 * i + 2];
      PetscCheck(ok, PETSC_COMM_SELF, PETSC_ERR_FP, "step %lld, t = %.6e s: NaN at node %d of %s", s->step, s->t, i, b.body->name.c_str());
    }
  }
  s->e.external += wg;
  PetscCall(PetscLogEventEnd(s->ev_integrate, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

// Interface work over the step with the mid-step velocities (F^n . dx).
PetscErrorCode PhaseWork(Solver *s, HostStep &h)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_integrate, 0, 0, 0, 0));
  for (size_t k = 0; k < s->contacts.size(); ++k) {
    double dW;
    PetscCall(ContactWorkIncrement(s->contacts[k], s->P, s->bodies[s->contact_body[k]].fb, h.dt, &dW));
    s->e.contact -= dW;
  }
  if (s->has_bond) {
    double dW;
    PetscCall(SolverBondWorkIncrement(s, h.dt, &dW)); // MPI: this rank's share
    s->e.bond -= dW;
  }
  PetscCall(PetscLogEventEnd(s->ev_integrate, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode RunPhase(Solver *s, StepPhase phase, HostStep &h)
{
  PetscFunctionBeginUser;
  switch (phase) {
  case STEP_NEIGHBORS: PetscCall(PhaseNeighbors(s, h)); break;
  case STEP_RATES: PetscCall(PhaseRates(s, h)); break;
  case STEP_STRESS: PetscCall(PhaseStress(s, h)); break;
  case STEP_CONTACT: PetscCall(PhaseContact(s, h)); break;
  case STEP_FEM: PetscCall(PhaseFem(s, h)); break;
  case STEP_REDUCE: PetscCall(PhaseReduce(s, h)); break;
  case STEP_BOND: PetscCall(PhaseBond(s, h)); break;
  case STEP_MOMENTUM: PetscCall(PhaseMomentum(s, h)); break;
  case STEP_INTEGRATE: PetscCall(PhaseIntegrate(s, h)); break;
  case STEP_WORK: PetscCall(PhaseWork(s, h)); break;
  case STEP_PHASE_COUNT: break;
  }
  PetscFunctionReturn(0);
}
} // namespace

// One step: the phases of STEP_PHASES (step_phases.hpp) in order.
PetscErrorCode SolverStep(Solver *s)
{
  PetscFunctionBeginUser;
  HostStep h;
  h.dt = s->dt, h.dts = s->dt_prev > 0 ? s->dt_prev : s->dt, h.dtv = 0.5 * (h.dt + h.dts), h.g = s->set.gravity;
  for (const StepPhaseInfo &ph : STEP_PHASES) PetscCall(RunPhase(s, ph.phase, h));
  // the interface forces' impulse (after the reduction: global on every rank)
  for (BodyState &b : s->bodies)
    for (int d = 0; d < 3; ++d) b.impulse[d] += h.dtv * b.interface_force[d];
  s->t += h.dt;
  s->dt_prev = h.dt;
  s->step++;
  s->particle_steps += s->P.n_owned;
  PetscFunctionReturn(0);
}
