// Verlet neighbour lists for the SPH pair passes, built from a cell list.
//
// Full lists (a pair appears as i->j and as j->i) in CSR form for the owned
// particles i in [0, n_owned); neighbours j run over [0, n_total) (owned and
// ghosts), i itself excluded, sorted by j so that every sum over neighbours
// has the same order whatever the cell layout (reproducible to the bit).
// A pair is listed when |x_i - x_j| < radius + skin at the build; the lists
// stay valid while no particle has moved more than skin/2 since (then no pair
// can have come closer than `radius` without being listed).

//
// The cluster lists group the owned particles in clusters of up to
// SPH_CLUSTER_SIZE particles close together (a seed, taken in a Morton order
// of cells of half the radius, and its nearest unassigned neighbours); the list of a cluster is the union of its
// members' full lists, ascending, so it may hold members themselves and, for
// each member, particles beyond its reach. The host SIMD passes
// (sph_host_cluster.hpp) run a cluster's members in the lanes of a vector
// over that list.
#pragma once

#include <petscsys.h>

#include <vector>

#include "sph/neighbor_view.hpp"

constexpr int SPH_CLUSTER_SIZE = 4;

// Host container: owns the arrays and the positions recorded at the build.
struct NeighborList {
  int n_owned = 0, n_total = 0;
  double radius = 0.0; // interaction radius (2h for the SPH kernels), m
  double skin = 0.0;   // extra list radius, m
  double cell = 0.0;   // cell size used at the last build, m (>= radius + skin)
  std::vector<int> offsets, indices;
  std::vector<int> cluster_members;                  // [SPH_CLUSTER_SIZE per cluster], -1 = empty lane
  std::vector<int> cluster_offsets, cluster_indices; // list of each cluster
  std::vector<double> x_build; // [3 n_total] positions at the build
  // cell-list scratch, kept between builds to avoid reallocation
  std::vector<int> cell_start, cell_items, cell_of;
};

// Builds the lists of the n_total positions x[3 n_total]. Errors on negative
// sizes, radius <= 0, skin < 0 or a non-finite position (naming the particle).
PetscErrorCode NeighborListBuild(NeighborList *nl, int n_owned, int n_total, const double *x, double radius, double skin);

// True when the lists must be rebuilt: the particle counts changed, or some
// particle in [0, n_total) moved more than skin/2 since the build.
bool NeighborListNeedsRebuild(const NeighborList &nl, int n_owned, int n_total, const double *x);

NeighborView NeighborListGetView(const NeighborList &nl);

// Cluster c has the members members[c SPH_CLUSTER_SIZE + lane] (-1: none;
// lane 0 always holds one) and the list indices[offsets[c] .. offsets[c + 1]).
// Every owned particle is the member of one cluster.
struct SphClusterView {
  int n_owned; // owned particles the lists were built for
  int n_clusters;
  const int *members;
  const int *offsets;
  const int *indices;
};
SphClusterView NeighborListGetClusterView(const NeighborList &nl);

// Bytes held by the lists proper (full and cluster lists, build positions).
size_t NeighborListBytes(const NeighborList &nl);
