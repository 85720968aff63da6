// Ghost particles and migration along the x slabs (see halo.hpp).
#include "solver/halo.hpp"

#include <petsctime.h>

#include <cmath>

#include "solver/solver.hpp"

namespace
{
double Wall()
{
  PetscLogDouble t;
  PetscTime(&t);
  return t;
}

// Fields the pair passes read from ghosts (the particle-field table's halo
// column): the rates pass reads x, v, mass, rho; the momentum pass (after
// rho += dt drho and the stress update) rho, stress, failed, cs, avf and, with the
// corrected form, ainv.
std::vector<SolverParticleArray> HaloFields(Solver *s, unsigned kind)
{
  const bool corrected = s->sph.momentum_form == SPH_MOMENTUM_CORRECTED;
  std::vector<SolverParticleArray> f;
  for (int k = 0; k < PF_COUNT; ++k)
    if (ParticleFieldInHalo(k, kind, corrected)) f.push_back({PARTICLE_FIELDS[k].name, &SolverField(s, k), PARTICLE_FIELDS[k].comps, ParticleFieldCarried(k)});
  return f;
}
std::vector<SolverParticleArray> RatesFields(Solver *s) { return HaloFields(s, PF_HALO_RATES); }
std::vector<SolverParticleArray> MomentumFields(Solver *s) { return HaloFields(s, PF_HALO_MOMENTUM); }

int Stride(const std::vector<SolverParticleArray> &f)
{
  int n = 0;
  for (const SolverParticleArray &a : f) n += a.bs;
  return n;
}

// Sends the listed owned particles' fields to the neighbours and writes what
// comes back into the ghost slots [np, np + nrecv[0]) (from the left) and
// [np + nrecv[0], n_total) (from the right).
PetscErrorCode ExchangeGhostFields(Solver *s, const std::vector<SolverParticleArray> &f)
{
  SolverMpi &m = s->mpi;
  const int stride = Stride(f);
  PetscFunctionBeginUser;
  const double t0 = Wall();
  for (int side = 0; side < 2; ++side) {
    std::vector<double> &sb = m.sbuf[side];
    sb.resize(m.send[side].size() * stride);
    size_t k = 0;
    for (int i : m.send[side])
      for (const SolverParticleArray &a : f)
        for (int c = 0; c < a.bs; ++c) sb[k++] = (*a.a)[(size_t)a.bs * i + c];
  }
  PetscCall(SolverHaloSendRecv(&m, stride));
  int g = s->np;
  for (int side = 0; side < 2; ++side) {
    size_t k = 0;
    for (int r = 0; r < m.nrecv[side]; ++r, ++g)
      for (const SolverParticleArray &a : f)
        for (int c = 0; c < a.bs; ++c) (*a.a)[(size_t)a.bs * g + c] = m.rbuf[side][k++];
  }
  m.t_halo += Wall() - t0;
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode SolverHaloSendRecv(SolverMpi *mp, int stride)
{
  SolverMpi &m = *mp;
  const int nbr[2] = {m.left, m.right};
  MPI_Request req[4];
  int nreq = 0;
  PetscFunctionBeginUser;
  for (int side = 0; side < 2; ++side) {
    PetscCheck(m.sbuf[side].size() == m.send[side].size() * stride, PETSC_COMM_SELF, PETSC_ERR_PLIB,
               "halo: send buffer %d holds %zu doubles, expected %zu x %d", side, m.sbuf[side].size(), m.send[side].size(), stride);
    std::vector<double> &rb = m.rbuf[side];
    rb.resize((size_t)m.nrecv[side] * stride);
    if (nbr[side] >= 0 && m.nrecv[side] > 0)
      PetscCallMPI(MPI_Irecv(rb.data(), (int)rb.size(), MPI_DOUBLE, nbr[side], 100 + (1 - side), m.comm, &req[nreq++]));
  }
  for (int side = 0; side < 2; ++side) {
    std::vector<double> &sb = m.sbuf[side];
    if (nbr[side] >= 0 && !sb.empty()) PetscCallMPI(MPI_Isend(sb.data(), (int)sb.size(), MPI_DOUBLE, nbr[side], 100 + side, m.comm, &req[nreq++]));
  }
  PetscCallMPI(MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE));
  PetscFunctionReturn(0);
}

PetscErrorCode SolverBuildGhostSet(Solver *s)
{
  SolverMpi &m = s->mpi;
  const int nbr[2] = {m.left, m.right};
  PetscFunctionBeginUser;
  for (int side = 0; side < 2; ++side) {
    m.send[side].clear();
    if (nbr[side] < 0) continue;
    for (int i = 0; i < s->np; ++i) {
      const double xi = s->x[3 * (size_t)i];
      if (side == 0 ? xi < m.slab_lo + m.width : xi >= m.slab_hi - m.width) m.send[side].push_back(i);
    }
  }
  int nsend[2] = {(int)m.send[0].size(), (int)m.send[1].size()};
  m.nrecv[0] = m.nrecv[1] = 0;
  // what goes left arrives at the left neighbour from its right
  PetscCallMPI(MPI_Sendrecv(&nsend[0], 1, MPI_INT, nbr[0] >= 0 ? nbr[0] : MPI_PROC_NULL, 11, &m.nrecv[1], 1, MPI_INT,
                            nbr[1] >= 0 ? nbr[1] : MPI_PROC_NULL, 11, m.comm, MPI_STATUS_IGNORE));
  PetscCallMPI(MPI_Sendrecv(&nsend[1], 1, MPI_INT, nbr[1] >= 0 ? nbr[1] : MPI_PROC_NULL, 12, &m.nrecv[0], 1, MPI_INT,
                            nbr[0] >= 0 ? nbr[0] : MPI_PROC_NULL, 12, m.comm, MPI_STATUS_IGNORE));
  SolverResizeParticles(s, m.nrecv[0] + m.nrecv[1]);
  m.n_ghost_builds++;
  PetscFunctionReturn(0);
}

PetscErrorCode SolverOutsideSlabCount(Solver *s, int *out)
{
  SolverMpi &m = s->mpi;
  PetscFunctionBeginUser;
  int n = 0;
  for (int i = 0; i < s->np; ++i) {
    const double xi = s->x[3 * (size_t)i];
    if (!(xi >= m.slab_lo && xi < m.slab_hi)) ++n;
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT, MPI_SUM, m.comm));
  *out = n;
  PetscFunctionReturn(0);
}

PetscErrorCode SolverMigrateIfNeeded(Solver *s, bool *migrated)
{
  PetscFunctionBeginUser;
  // Particles outside their slab are still handled correctly until now (the
  // ghost layer covers the drift); at a rebuild they move to their owner.
  int out;
  PetscCall(SolverOutsideSlabCount(s, &out));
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
  PetscCall(ExchangeGhostFields(s, RatesFields(s)));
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
  SolverMpi &m = s->mpi;
  PetscFunctionBeginUser;
  m.comm = PETSC_COMM_WORLD;
  PetscCallMPI(MPI_Comm_rank(m.comm, &m.rank));
  PetscCallMPI(MPI_Comm_size(m.comm, &m.size));
  {
    MPI_Comm node;
    PetscCallMPI(MPI_Comm_split_type(m.comm, MPI_COMM_TYPE_SHARED, m.rank, MPI_INFO_NULL, &node));
    PetscCallMPI(MPI_Comm_rank(node, &m.node_rank));
    PetscCallMPI(MPI_Comm_free(&node));
  }
  m.body_share = m.rank == 0 ? 1.0 : 0.0;
  m.slab_lo = s->model->slab_lo, m.slab_hi = s->model->slab_hi;
  m.left = m.rank > 0 ? m.rank - 1 : -1;
  m.right = m.rank < m.size - 1 ? m.rank + 1 : -1;
  const double skin = s->set.skin_factor * s->sph.spacing;
  m.width = 2.0 * s->sph.h + skin;
  // Ghosts and migrants come from the next slab only: an interior slab must
  // be wider than the ghost layer plus the drift allowed between rebuilds.
  const double w = m.slab_hi - m.slab_lo;
  int bad = (m.left >= 0 && m.right >= 0 && w < m.width + skin) ? 1 : 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, m.comm));
  PetscCheck(!bad, m.comm, PETSC_ERR_ARG_OUTOFRANGE,
             "%d ranks: a slab of x is narrower than 2h + 2 skin = %g m (-sph_spacing, -sph_h_factor, -sph_skin); use fewer ranks", m.size,
             m.width + skin);
  PetscFunctionReturn(0);
}

std::vector<double> &SolverField(Solver *s, int f)
{
  static std::vector<double> Solver::*const member[PF_COUNT] = {
#define RC_PF_MEMBER(m, ...) &Solver::m,
      RC_PARTICLE_FIELDS(RC_PF_MEMBER)
#undef RC_PF_MEMBER
  };
  return s->*member[f];
}

std::vector<SolverParticleArray> SolverParticleArrays(Solver *s)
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
  SolverMpi &m = s->mpi;
  const double skin = s->set.skin_factor * s->sph.spacing;
  PetscFunctionBeginUser;
  if (m.size == 1) {
    if (NeighborListNeedsRebuild(s->nl, P.n_owned, P.n_total, P.x)) PetscCall(NeighborListBuild(&s->nl, P.n_owned, P.n_total, P.x, 2.0 * s->sph.h, skin));
    PetscFunctionReturn(0);
  }
  // Ghost copies of this step's positions and velocities first: the staleness
  // test covers them too (the same particles the one-rank test sees).
  PetscCall(ExchangeGhostFields(s, RatesFields(s)));
  int rebuild = NeighborListNeedsRebuild(s->nl, P.n_owned, P.n_total, P.x) ? 1 : 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &rebuild, 1, MPI_INT, MPI_LOR, m.comm));
  if (!rebuild) PetscFunctionReturn(0);
  PetscCall(SolverMigrateIfNeeded(s, nullptr));
  PetscCall(BuildGhosts(s));
  PetscCall(NeighborListBuild(&s->nl, P.n_owned, P.n_total, P.x, 2.0 * s->sph.h, skin));
  PetscFunctionReturn(0);
}

PetscErrorCode SolverHaloMomentum(Solver *s)
{
  PetscFunctionBeginUser;
  if (s->mpi.size > 1) PetscCall(ExchangeGhostFields(s, MomentumFields(s)));
  PetscFunctionReturn(0);
}

PetscErrorCode SolverMigrate(Solver *s)
{
  SolverMpi &m = s->mpi;
  const int nbr[2] = {m.left, m.right};
  PetscFunctionBeginUser;
  const double t0 = Wall();
  std::vector<SolverParticleArray> st;
  for (const SolverParticleArray &a : SolverParticleArrays(s))
    if (a.state) st.push_back(a);
  const int stride = Stride(st);
  std::vector<double> sb[2], rb[2];
  int keep = 0, nsend[2] = {0, 0};
  for (int i = 0; i < s->np; ++i) {
    const double xi = s->x[3 * (size_t)i];
    const int side = xi < m.slab_lo ? 0 : (xi >= m.slab_hi ? 1 : -1);
    PetscCheck(side < 0 || nbr[side] >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "particle id %.0f at x = %g m has no owner", s->id[i], xi);
    if (side >= 0) {
      for (const SolverParticleArray &a : st)
        for (int c = 0; c < a.bs; ++c) sb[side].push_back((*a.a)[(size_t)a.bs * i + c]);
      ++nsend[side];
      continue;
    }
    if (keep != i)
      for (const SolverParticleArray &a : st)
        for (int c = 0; c < a.bs; ++c) (*a.a)[(size_t)a.bs * keep + c] = (*a.a)[(size_t)a.bs * i + c];
    ++keep;
  }
  int nrecv[2] = {0, 0};
  PetscCallMPI(MPI_Sendrecv(&nsend[0], 1, MPI_INT, nbr[0] >= 0 ? nbr[0] : MPI_PROC_NULL, 21, &nrecv[1], 1, MPI_INT,
                            nbr[1] >= 0 ? nbr[1] : MPI_PROC_NULL, 21, m.comm, MPI_STATUS_IGNORE));
  PetscCallMPI(MPI_Sendrecv(&nsend[1], 1, MPI_INT, nbr[1] >= 0 ? nbr[1] : MPI_PROC_NULL, 22, &nrecv[0], 1, MPI_INT,
                            nbr[0] >= 0 ? nbr[0] : MPI_PROC_NULL, 22, m.comm, MPI_STATUS_IGNORE));
  MPI_Request req[4];
  int nreq = 0;
  for (int side = 0; side < 2; ++side) {
    rb[side].resize((size_t)nrecv[side] * stride);
    if (nrecv[side] > 0) PetscCallMPI(MPI_Irecv(rb[side].data(), (int)rb[side].size(), MPI_DOUBLE, nbr[side], 31 + (1 - side), m.comm, &req[nreq++]));
  }
  for (int side = 0; side < 2; ++side)
    if (nsend[side] > 0) PetscCallMPI(MPI_Isend(sb[side].data(), (int)sb[side].size(), MPI_DOUBLE, nbr[side], 31 + side, m.comm, &req[nreq++]));
  PetscCallMPI(MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE));
  // Arrivals after the kept particles: from the left, then from the right.
  s->np = keep + nrecv[0] + nrecv[1];
  SolverResizeParticles(s, 0);
  int g = keep;
  for (int side = 0; side < 2; ++side) {
    size_t k = 0;
    for (int r = 0; r < nrecv[side]; ++r, ++g) {
      for (const SolverParticleArray &a : st)
        for (int c = 0; c < a.bs; ++c) (*a.a)[(size_t)a.bs * g + c] = rb[side][k++];
      const double xg = s->x[3 * (size_t)g];
      PetscCheck(xg >= m.slab_lo && xg < m.slab_hi, PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "migration: particle id %.0f at x = %g m skipped a slab (slab %g .. %g m); the neighbour lists were not rebuilt in time",
                 s->id[g], xg, m.slab_lo, m.slab_hi);
    }
  }
  long long moved = nsend[0] + nsend[1];
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &moved, 1, MPI_LONG_LONG, MPI_SUM, m.comm));
  m.n_migrated += moved;
  m.n_migrations++;
  PetscCall(SolverParticlesChanged(s));
  m.t_migrate += Wall() - t0;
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

int SolverMpiDeviceIndex(const SolverMpi &mpi, int ndev) { return ndev > 0 ? mpi.node_rank % ndev : -1; }
