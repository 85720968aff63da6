// Ghost particles and migration along the x slabs (see halo.hpp).
#include "solver/halo.hpp"

#include <cmath>

#include "solver/solver.hpp"

namespace
{
// Fields the pair passes read from ghosts (the particle-field table's halo
// column): the rates pass reads x, v, mass, rho; the momentum pass (after
// rho += dt drho and the stress update) rho, stress, failed, cs, avf and, with the
// corrected form, ainv.
std::vector<ParArray> HaloFields(Solver *s, unsigned kind)
{
  const bool corrected = s->sph.momentum_form == SPH_MOMENTUM_CORRECTED;
  std::vector<ParArray> f;
  for (int k = 0; k < PF_COUNT; ++k)
    if (ParticleFieldInHalo(k, kind, corrected)) f.push_back({&SolverField(s, k), PARTICLE_FIELDS[k].comps});
  return f;
}

// The ghosts of the listed fields (parallel layer).
PetscErrorCode ExchangeGhostFields(Solver *s, unsigned kind) { return ParExchangeGhosts(&s->mpi, HaloFields(s, kind), s->np); }
} // namespace

PetscErrorCode SolverBuildGhostSet(Solver *s)
{
  PetscFunctionBeginUser;
  int n_ghost;
  PetscCall(ParBuildSendLists(&s->mpi, s->x.data(), s->np, &n_ghost));
  SolverResizeParticles(s, n_ghost);
  PetscFunctionReturn(0);
}

PetscErrorCode SolverMigrateIfNeeded(Solver *s, bool *migrated)
{
  PetscFunctionBeginUser;
  // Particles outside their slab are still handled correctly until now (the
  // ghost layer covers the drift); at a rebuild they move to their owner.
  int out;
  PetscCall(ParCountOutside(&s->mpi, s->x.data(), s->np, &out));
  if (out > 0) PetscCall(SolverMigrate(s));
  if (migrated) *migrated = out > 0;
  PetscFunctionReturn(0);
}

namespace
{
// New ghost set (owned particles within the ghost width of each neighbour's
// slab) and the ghosts' rates fields.
PetscErrorCode BuildGhosts(Solver *s)
{
  PetscFunctionBeginUser;
  PetscCall(SolverBuildGhostSet(s));
  PetscCall(ExchangeGhostFields(s, PF_HALO_RATES));
  PetscFunctionReturn(0);
}

// Copies an owned-particle working array into a swarm field.
PetscErrorCode PutSwarmField(DM sw, const char name[], const std::vector<double> &src, int np)
{
  PetscInt bs;
  double *a;
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetField(sw, name, &bs, nullptr, (void **)&a));
  for (size_t i = 0; i < (size_t)np * bs; ++i) a[i] = src[i];
  PetscCall(DMSwarmRestoreField(sw, name, &bs, nullptr, (void **)&a));
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode SolverMpiSetup(Solver *s)
{
  PetscFunctionBeginUser;
  // Ghosts within the kernel support 2h plus the neighbour-list skin; a
  // particle may drift a skin between rebuilds.
  const double skin = s->set.skin_factor * s->sph.spacing;
  PetscCall(ParCommSetup(&s->mpi, PETSC_COMM_WORLD, s->model->slab_lo, s->model->slab_hi, 2.0 * s->sph.h + skin, skin, "2h + 2 skin",
                         "-sph_spacing, -sph_h_factor, -sph_skin"));
  PetscFunctionReturn(0);
}

std::vector<double> &SolverField(SolverState *s, int f)
{
  static std::vector<double> SolverState::*const member[PF_COUNT] = {
#define RC_PF_MEMBER(m, ...) &SolverState::m,
      RC_PARTICLE_FIELDS(RC_PF_MEMBER)
#undef RC_PF_MEMBER
  };
  return s->*member[f];
}

std::vector<SolverParticleArray> SolverParticleArrays(SolverState *s)
{
  std::vector<SolverParticleArray> a;
  for (int f = 0; f < PF_COUNT; ++f) a.push_back({PARTICLE_FIELDS[f].name, &SolverField(s, f), PARTICLE_FIELDS[f].comps, ParticleFieldCarried(f)});
  return a;
}

void SolverResizeParticles(Solver *s, int n_ghost)
{
  const size_t n = (size_t)s->np + n_ghost;
  for (const SolverParticleArray &a : SolverParticleArrays(s)) a.a->resize(n * a.bs, 0.0);
  SolverPointParticles(s);
  s->P.n_total = (int)n;
}

PetscErrorCode SolverNeighbors(Solver *s)
{
  SphParticles &P = s->P;
  ParComm &m = s->mpi;
  const double skin = s->set.skin_factor * s->sph.spacing;
  PetscFunctionBeginUser;
  if (m.size == 1) {
    if (NeighborListNeedsRebuild(s->nl, P.n_owned, P.n_total, P.x)) PetscCall(NeighborListBuild(&s->nl, P.n_owned, P.n_total, P.x, 2.0 * s->sph.h, skin));
    PetscFunctionReturn(0);
  }
  // Ghost copies of this step's positions and velocities first: the staleness
  // test covers them too (the same particles the one-rank test sees).
  PetscCall(ExchangeGhostFields(s, PF_HALO_RATES));
  int rebuild = NeighborListNeedsRebuild(s->nl, P.n_owned, P.n_total, P.x) ? 1 : 0;
  PetscCall(ParAny(m, &rebuild));
  if (!rebuild) PetscFunctionReturn(0);
  PetscCall(SolverMigrateIfNeeded(s, nullptr));
  PetscCall(BuildGhosts(s));
  PetscCall(NeighborListBuild(&s->nl, P.n_owned, P.n_total, P.x, 2.0 * s->sph.h, skin));
  PetscFunctionReturn(0);
}

PetscErrorCode SolverHaloMomentum(Solver *s)
{
  PetscFunctionBeginUser;
  if (s->mpi.size > 1) PetscCall(ExchangeGhostFields(s, PF_HALO_MOMENTUM));
  PetscFunctionReturn(0);
}

PetscErrorCode SolverMigrate(Solver *s)
{
  PetscFunctionBeginUser;
  const double t0 = ParWall();
  std::vector<ParArray> st; // the carried rows of the particle-field table
  for (const SolverParticleArray &a : SolverParticleArrays(s))
    if (a.state) st.push_back({a.a, a.bs});
  PetscCall(ParMigrate(&s->mpi, st, s->x, s->id, &s->np));
  SolverResizeParticles(s, 0);
  PetscCall(SolverParticlesChanged(s));
  s->mpi.t_migrate += ParWall() - t0;
  PetscFunctionReturn(0);
}

void SolverMarkMidspan(Solver *s)
{
  const Model *m = s->model;
  const CaseOptions &c = m->opt;
  s->midspan_particles.clear();
  s->midspan_group.clear();
  const double w = std::fmax(s->set.midspan_window, 0.5 * m->lattice.spacing[0]); // at least the midspan column
  // Over each support: the bottom-face particles above the support block (at
  // least one column), whose mean settlement is subtracted from midspan's, as
  // the tests' laser frame measures the deflection relative to the supports.
  const double ws = std::fmax(0.5 * c.support_width, 0.5 * m->lattice.spacing[0]);
  const double xg[3] = {c.x_mid, c.x_left_support, c.x_right_support}, wg[3] = {w, ws, ws};
  for (int p = 0; p < s->np; ++p) {
    if (!(s->x0[3 * p + 2] < m->lattice.spacing[2])) continue;
    for (int g = 0; g < 3; ++g)
      if (std::fabs(s->x0[3 * p] - xg[g]) <= wg[g] * (1 + 1e-9)) {
        s->midspan_particles.push_back(p);
        s->midspan_group.push_back(g);
        break;
      }
  }
}

PetscErrorCode SolverParticlesChanged(Solver *s)
{
  DM sw = s->model->swarm;
  PetscFunctionBeginUser;
  PetscInt n;
  PetscCall(DMSwarmGetLocalSize(sw, &n));
  if (n != s->np) PetscCall(DMSwarmSetLocalSizes(sw, s->np, 4));
  for (int f = 0; f < PF_COUNT; ++f) // every swarm field (the particle-field table's swarm column)
    if (PARTICLE_FIELDS[f].swarm) PetscCall(PutSwarmField(sw, ParticleSwarmName(f), SolverField(s, f), s->np));
  SolverMarkMidspan(s);
  SectionRecorderMarkParticles(s);
  for (ContactInterface &ci : s->contacts) PetscCall(ContactInvalidate(&ci));
  s->bond.motion_step = -1, s->bond.motion_summed = false; // the kept concrete motion at the bar nodes is for the old numbering
  if (s->has_bond && s->mpi.size > 1) PetscCall(SolverBondRestencil(s)); // one rank: the set never changes
  // The ghost set and the lists refer to the old numbering.
  s->mpi.send[0].clear(), s->mpi.send[1].clear();
  s->mpi.nrecv[0] = s->mpi.nrecv[1] = 0;
  s->nl = NeighborList();
  PetscFunctionReturn(0);
}
