// The parallel layer: a 1-D slab decomposition along x and the messages it
// needs, knowing no physics. Items (particles) are rows of arrays of doubles
// (ParArray: a vector and its doubles per item) with a position whose first
// component is the slab coordinate; each rank owns the items of its slab
// [slab_lo, slab_hi) and holds ghost copies of its neighbours' items within
// `width` of its slab faces. The callers (solver/halo.cpp, solver/reduce.cpp,
// solver/bond_dist.cpp, backend/cuda_backend.cpp) decide which arrays travel
// and what is summed; this layer moves and sums them.
//
//   ParCommSetup            ranks, neighbours, slab, ghost width (checked)
//   ParBuildSendLists       the owned items each neighbour needs as ghosts
//   ParExchangeGhosts       pack, ParHaloSendRecv, unpack into the ghost slots
//   ParCountOutside         items that left their slab, summed over ranks
//   ParMigrate              items that left their slab go to the neighbour
//   ParSum/ParMax/ParMin/ParAny   reductions over ranks (in place)
//   ParOwnRange             a contiguous share of n items per rank
//   ParGatherShares         every rank's share of replicated arrays, to all
// With one rank no call sends a message and every reduction is the identity.
#pragma once

#include <petscsys.h>

#include <vector>

struct ParComm {
  MPI_Comm comm = MPI_COMM_NULL;
  int rank = 0, size = 1;
  int node_rank = 0;                // rank among the ranks of this host (GPU choice)
  int left = -1, right = -1;        // neighbour ranks along x (-1 at the ends)
  double slab_lo = 0, slab_hi = 0;  // owned slab of x (-/+ huge at the ends), m
  double width = 0;                 // ghost layer, m
  double body_share = 1;            // 1 on rank 0, 0 elsewhere: replicated terms counted once

  // Ghost set: owned indices sent to the left [0] and right [1] neighbour,
  // ghosts received from each.
  std::vector<int> send[2];
  int nrecv[2] = {0, 0};
  std::vector<double> sbuf[2], rbuf[2];

  // Counters and timers (seconds) for the report.
  long long n_migrations = 0, n_migrated = 0, n_ghost_builds = 0;
  double t_halo = 0, t_body_reduce = 0, t_bond_reduce = 0, t_migrate = 0;
};

// An array of items, bs doubles each.
struct ParArray {
  std::vector<double> *a;
  int bs;
};
// Doubles per item of a set of arrays.
int ParStride(const std::vector<ParArray> &f);
// Wall-clock seconds (the timers above).
double ParWall();

// comm's ranks as slabs [slab_lo, slab_hi) of x in rank order, a ghost layer
// of `width`; an interior slab must be wider than width + drift (ghosts and
// migrants come from the next slab only; drift: what an item may move
// between two ghost-set builds). A failure names width + drift (what) and
// the options behind them.
PetscErrorCode ParCommSetup(ParComm *m, MPI_Comm comm, double slab_lo, double slab_hi, double width, double drift, const char what[],
                            const char options[]);
// m.sbuf[side] (send[side].size() x stride doubles, filled by the caller) go
// to the left / right neighbour; m.rbuf[side] (nrecv[side] x stride) receive
// theirs (the ghosts' slots from the left come first).
PetscErrorCode ParHaloSendRecv(ParComm *m, int stride);
// Send lists from the owned positions x[3 np] (the items within width of a
// neighbour's slab) and receive counts; *n_ghost: the ghosts to come.
PetscErrorCode ParBuildSendLists(ParComm *m, const double *x, int np, int *n_ghost);
// Sends the listed owned items of the arrays to the neighbours and writes
// what comes back into the ghost slots [np, np + nrecv[0]) (from the left)
// and [np + nrecv[0], np + nrecv[0] + nrecv[1]) (from the right).
PetscErrorCode ParExchangeGhosts(ParComm *m, const std::vector<ParArray> &f, int np);
// Owned items outside their slab (x[3 np]), summed over ranks (collective).
PetscErrorCode ParCountOutside(const ParComm *m, const double *x, int np, int *out);
// Moves the owned items that left their slab to the neighbour that owns it:
// every array of f (among them x, the positions, and id, labels for the
// messages) keeps its staying items in order, then those from the left, then
// from the right, each resized to *np (updated) items. Collective.
PetscErrorCode ParMigrate(ParComm *m, const std::vector<ParArray> &f, const std::vector<double> &x, const std::vector<double> &id, int *np);

// Reductions over the ranks of m, in place.
PetscErrorCode ParSum(const ParComm &m, double *a, int n);
PetscErrorCode ParSum(const ParComm &m, int *a, int n);
PetscErrorCode ParSum(const ParComm &m, long long *a, int n);
PetscErrorCode ParMax(const ParComm &m, double *a, int n);
PetscErrorCode ParMax(const ParComm &m, int *a, int n);
PetscErrorCode ParMin(const ParComm &m, double *a, int n);
PetscErrorCode ParMin(const ParComm &m, int *a, int n);
// Logical or over ranks.
PetscErrorCode ParAny(const ParComm &m, int *flag);

// This rank's contiguous share [*begin, *end) of n items.
void ParOwnRange(const ParComm &m, long long n, int *begin, int *end);
// A replicated array of items, per doubles each, of which this rank holds
// the share [begin, end).
struct ParShare {
  std::vector<double> *a;
  size_t per;
  int begin, end;
};
// Every rank's share of every array to all ranks (one message).
PetscErrorCode ParGatherShares(const ParComm &m, const std::vector<ParShare> &shares);
// Device for this rank with ndev devices on its host.
int ParDeviceIndex(const ParComm &m, int ndev);
