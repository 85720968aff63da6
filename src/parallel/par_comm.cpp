// The parallel layer: slabs, ghosts, migration, reductions (see par_comm.hpp).
#include "parallel/par_comm.hpp"

#include <petsctime.h>

#include <algorithm>

double ParWall()
{
  PetscLogDouble t;
  PetscTime(&t);
  return t;
}

int ParStride(const std::vector<ParArray> &f)
{
  int n = 0;
  for (const ParArray &a : f) n += a.bs;
  return n;
}

PetscErrorCode ParCommSetup(ParComm *mp, MPI_Comm comm, double slab_lo, double slab_hi, double width, double drift, const char what[], const char options[])
{
  ParComm &m = *mp;
  PetscFunctionBeginUser;
  m.comm = comm;
  PetscCallMPI(MPI_Comm_rank(m.comm, &m.rank));
  PetscCallMPI(MPI_Comm_size(m.comm, &m.size));
  {
    MPI_Comm node;
    PetscCallMPI(MPI_Comm_split_type(m.comm, MPI_COMM_TYPE_SHARED, m.rank, MPI_INFO_NULL, &node));
    PetscCallMPI(MPI_Comm_rank(node, &m.node_rank));
    PetscCallMPI(MPI_Comm_free(&node));
  }
  m.body_share = m.rank == 0 ? 1.0 : 0.0;
  m.slab_lo = slab_lo, m.slab_hi = slab_hi;
  m.left = m.rank > 0 ? m.rank - 1 : -1;
  m.right = m.rank < m.size - 1 ? m.rank + 1 : -1;
  m.width = width;
  // Ghosts and migrants come from the next slab only: an interior slab must
  // be wider than the ghost layer plus the drift allowed between rebuilds.
  const double w = m.slab_hi - m.slab_lo;
  int bad = (m.left >= 0 && m.right >= 0 && w < m.width + drift) ? 1 : 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, m.comm));
  PetscCheck(!bad, m.comm, PETSC_ERR_ARG_OUTOFRANGE, "%d ranks: a slab of x is narrower than %s = %g m (%s); use fewer ranks", m.size, what,
             m.width + drift, options);
  PetscFunctionReturn(0);
}

PetscErrorCode ParHaloSendRecv(ParComm *mp, int stride)
{
  ParComm &m = *mp;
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

PetscErrorCode ParBuildSendLists(ParComm *mp, const double *x, int np, int *n_ghost)
{
  ParComm &m = *mp;
  const int nbr[2] = {m.left, m.right};
  PetscFunctionBeginUser;
  for (int side = 0; side < 2; ++side) {
    m.send[side].clear();
    if (nbr[side] < 0) continue;
    for (int i = 0; i < np; ++i) {
      const double xi = x[3 * (size_t)i];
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
  *n_ghost = m.nrecv[0] + m.nrecv[1];
  m.n_ghost_builds++;
  PetscFunctionReturn(0);
}

PetscErrorCode ParExchangeGhosts(ParComm *mp, const std::vector<ParArray> &f, int np)
{
  ParComm &m = *mp;
  const int stride = ParStride(f);
  PetscFunctionBeginUser;
  const double t0 = ParWall();
  for (int side = 0; side < 2; ++side) {
    std::vector<double> &sb = m.sbuf[side];
    sb.resize(m.send[side].size() * stride);
    size_t k = 0;
    for (int i : m.send[side])
      for (const ParArray &a : f)
        for (int c = 0; c < a.bs; ++c) sb[k++] = (*a.a)[(size_t)a.bs * i + c];
  }
  PetscCall(ParHaloSendRecv(&m, stride));
  int g = np;
  for (int side = 0; side < 2; ++side) {
    size_t k = 0;
    for (int r = 0; r < m.nrecv[side]; ++r, ++g)
      for (const ParArray &a : f)
        for (int c = 0; c < a.bs; ++c) (*a.a)[(size_t)a.bs * g + c] = m.rbuf[side][k++];
  }
  m.t_halo += ParWall() - t0;
  PetscFunctionReturn(0);
}

PetscErrorCode ParCountOutside(const ParComm *mp, const double *x, int np, int *out)
{
  const ParComm &m = *mp;
  PetscFunctionBeginUser;
  int n = 0;
  for (int i = 0; i < np; ++i) {
    const double xi = x[3 * (size_t)i];
    if (!(xi >= m.slab_lo && xi < m.slab_hi)) ++n;
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_INT, MPI_SUM, m.comm));
  *out = n;
  PetscFunctionReturn(0);
}

PetscErrorCode ParMigrate(ParComm *mp, const std::vector<ParArray> &st, const std::vector<double> &x, const std::vector<double> &id, int *np)
{
  ParComm &m = *mp;
  const int nbr[2] = {m.left, m.right};
  PetscFunctionBeginUser;
  const int stride = ParStride(st);
  std::vector<double> sb[2], rb[2];
  int keep = 0, nsend[2] = {0, 0};
  for (int i = 0; i < *np; ++i) {
    const double xi = x[3 * (size_t)i];
    const int side = xi < m.slab_lo ? 0 : (xi >= m.slab_hi ? 1 : -1);
    PetscCheck(side < 0 || nbr[side] >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "particle id %.0f at x = %g m has no owner", id[i], xi);
    if (side >= 0) {
      for (const ParArray &a : st)
        for (int c = 0; c < a.bs; ++c) sb[side].push_back((*a.a)[(size_t)a.bs * i + c]);
      ++nsend[side];
      continue;
    }
    if (keep != i)
      for (const ParArray &a : st)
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
  // Arrivals after the kept items: from the left, then from the right.
  *np = keep + nrecv[0] + nrecv[1];
  for (const ParArray &a : st) a.a->resize((size_t)*np * a.bs, 0.0);
  int g = keep;
  for (int side = 0; side < 2; ++side) {
    size_t k = 0;
    for (int r = 0; r < nrecv[side]; ++r, ++g) {
      for (const ParArray &a : st)
        for (int c = 0; c < a.bs; ++c) (*a.a)[(size_t)a.bs * g + c] = rb[side][k++];
      const double xg = x[3 * (size_t)g];
      PetscCheck(xg >= m.slab_lo && xg < m.slab_hi, PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "migration: particle id %.0f at x = %g m skipped a slab (slab %g .. %g m); the neighbour lists were not rebuilt in time", id[g],
                 xg, m.slab_lo, m.slab_hi);
    }
  }
  long long moved = nsend[0] + nsend[1];
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &moved, 1, MPI_LONG_LONG, MPI_SUM, m.comm));
  m.n_migrated += moved;
  m.n_migrations++;
  PetscFunctionReturn(0);
}

namespace
{
template <class T>
PetscErrorCode Reduce(const ParComm &m, T *a, int n, MPI_Datatype type, MPI_Op op)
{
  PetscFunctionBeginUser;
  if (m.size > 1 && n > 0) PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, a, n, type, op, m.comm));
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode ParSum(const ParComm &m, double *a, int n) { return Reduce(m, a, n, MPI_DOUBLE, MPI_SUM); }
PetscErrorCode ParSum(const ParComm &m, int *a, int n) { return Reduce(m, a, n, MPI_INT, MPI_SUM); }
PetscErrorCode ParSum(const ParComm &m, long long *a, int n) { return Reduce(m, a, n, MPI_LONG_LONG, MPI_SUM); }
PetscErrorCode ParMax(const ParComm &m, double *a, int n) { return Reduce(m, a, n, MPI_DOUBLE, MPI_MAX); }
PetscErrorCode ParMax(const ParComm &m, int *a, int n) { return Reduce(m, a, n, MPI_INT, MPI_MAX); }
PetscErrorCode ParMin(const ParComm &m, double *a, int n) { return Reduce(m, a, n, MPI_DOUBLE, MPI_MIN); }
PetscErrorCode ParMin(const ParComm &m, int *a, int n) { return Reduce(m, a, n, MPI_INT, MPI_MIN); }
PetscErrorCode ParAny(const ParComm &m, int *flag) { return Reduce(m, flag, 1, MPI_INT, MPI_LOR); }

void ParOwnRange(const ParComm &m, long long n, int *begin, int *end)
{
  *begin = (int)(n * m.rank / m.size);
  *end = (int)(n * (m.rank + 1) / m.size);
}

PetscErrorCode ParGatherShares(const ParComm &m, const std::vector<ParShare> &shares)
{
  PetscFunctionBeginUser;
  if (m.size == 1) PetscFunctionReturn(0);
  // The owners' values, zeros elsewhere, summed: one message for all arrays.
  std::vector<double> buf;
  for (const ParShare &s : shares) {
    const size_t k0 = buf.size();
    buf.resize(k0 + s.a->size(), 0.0);
    std::copy(s.a->begin() + s.per * s.begin, s.a->begin() + s.per * s.end, buf.begin() + k0 + s.per * s.begin);
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, buf.data(), (int)buf.size(), MPI_DOUBLE, MPI_SUM, m.comm));
  size_t k = 0;
  for (const ParShare &s : shares) {
    std::copy(buf.begin() + k, buf.begin() + k + s.a->size(), s.a->begin());
    k += s.a->size();
  }
  PetscFunctionReturn(0);
}

int ParDeviceIndex(const ParComm &m, int ndev) { return ndev > 0 ? m.node_rank % ndev : -1; }
