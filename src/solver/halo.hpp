// MPI side of the solver: the concrete particles are split into slabs along
// the beam axis x (the ranks' DMDA slabs, Model::slab_lo/hi); each rank
// integrates the particles it owns and holds ghost copies of its neighbours'
// particles within 2h + skin of its slab faces. The Hex8 nodes are
// replicated: every rank integrates every node on identical data. With the
// host backend each rank computes the internal forces of its share of every
// body's elements (SolverBodyOwnership); those partial forces and the
// interface forces on the nodes are summed over ranks before the update.
//
// A step (host backend), with the calls step.cpp makes:
//   SolverNeighbors        ghost refresh (x, v, mass, rho); when any rank's
//                          lists are stale: migration (if a particle left its
//                          slab), new ghost set, new lists
//   rates, rho, stress
//   contact                (owned particles only, partial node forces)
//   FEM                    internal forces of this rank's elements (partial)
//   SolverReduceBodyForces sum of the node forces and interface sums over ranks
//   bond                   SolverBondApply (stencils split by owner, the concrete
//                          motion at each bar node summed over ranks)
//   SolverHaloMomentum     ghost refresh (rho, stress, failed, cs, avf; ainv with the
//                          corrected form: the table's halo column)
//   momentum, integrate
// With one rank every call reduces to the serial code path (no messages).
//
// Energies: Solver::e holds this rank's share (sums over owned particles and
// local contact pairs; the gravity work of the replicated nodes counted on
// rank 0 only, by ParComm::body_share; each element's internal and
// hourglass energy on the rank that steps it); SolverEnergiesGlobal sums them.
//
// GPU (-backend cuda): one device per rank, ParDeviceIndex (the rank
// within its node modulo the device count). The backend runs the same calls
// around its device arrays (backend/cuda_backend.cpp): the ghosts' fields
// are packed on the device and exchanged through host buffers
// (ParHaloSendRecv); the rebuild test is reduced over ranks; at a rebuild
// the positions (and, when a particle left its slab, the whole state) come
// back for SolverMigrateIfNeeded and SolverBuildGhostSet; the node forces of
// the contact bodies and the bond's concrete motion are summed over ranks in
// the middle of the step.
#pragma once

#include <petscsys.h>

#include <vector>

#include "coupling/bond_host.hpp"
#include "coupling/contact_host.hpp"
#include "parallel/par_comm.hpp"

struct Solver;
struct SolverState;
struct Energies;

// The solver's use of the parallel layer (parallel/par_comm.hpp, which moves
// and sums arrays and knows no physics): which particle fields travel, which
// sums a step needs. Solver::mpi is its ParComm.
//
// Slab, neighbours and ghost width from the model (called by SolverCreate).
PetscErrorCode SolverMpiSetup(Solver *s);

// Per-particle arrays of the solver, one per row of the particle-field table
// (sph/particle_fields.hpp), in its order: state (FIXED and STATE rows,
// carried by migration and checkpoints) and scratch (resized only). bs:
// doubles per particle.
struct SolverParticleArray {
  const char *name;
  std::vector<double> *a;
  int bs;
  bool state;
};
std::vector<SolverParticleArray> SolverParticleArrays(SolverState *s);
// The solver's array of table row f (ParticleField).
std::vector<double> &SolverField(SolverState *s, int f);

// Resizes every per-particle array to np owned + n_ghost ghosts and points
// s->P at them.
void SolverResizeParticles(Solver *s, int n_ghost);

// Neighbour lists for this step (see the file comment).
PetscErrorCode SolverNeighbors(Solver *s);
// Ghost refresh before the momentum pass.
PetscErrorCode SolverHaloMomentum(Solver *s);
// Pieces of SolverNeighbors that the CUDA backend (one GPU per rank) runs
// around its device arrays (with ParHaloSendRecv and ParCountOutside of the
// parallel layer, parallel/par_comm.hpp):
// New ghost set from the owned positions s->x: send lists, receive counts,
// every per-particle array resized to np + ghosts (the ghost slots are not
// filled: the caller refreshes them).
PetscErrorCode SolverBuildGhostSet(Solver *s);
// SolverMigrate when any rank holds a particle outside its slab (collective);
// *migrated (may be null) tells whether it ran.
PetscErrorCode SolverMigrateIfNeeded(Solver *s, bool *migrated);
// Moves the particles that left their slab to the neighbour that owns them
// (full state), then SolverParticlesChanged. Called by SolverNeighbors.
PetscErrorCode SolverMigrate(Solver *s);
// After the owned set changed (migration, restart): rewrites the DMSwarm,
// re-marks the midspan particles, rebuilds the bond stencils, forgets the
// contact candidates and the ghost set.
PetscErrorCode SolverParticlesChanged(Solver *s);
// Midspan bottom-fibre particles among the owned ones (recorders).
void SolverMarkMidspan(Solver *s);

// Elements each rank steps (BodyState::own_begin/own_end): with the host
// backend a contiguous share of every body's elements per rank (the partial
// internal forces are summed with the interface forces), with the CUDA
// backend all of them on every rank, counted by rank 0 in the recorders.
void SolverBodyOwnership(Solver *s);
// Host backend on several ranks: gathers every body's element state (stress,
// eps_p, hg, regional work) from the ranks that step it, so every rank holds
// all of it (before field output and checkpoints). No-op otherwise.
PetscErrorCode SolverSyncBodyElements(Solver *s);

// Sums the partial interface forces on the body nodes (b.f, and
// interface_force) over ranks.
PetscErrorCode SolverReduceBodyForces(Solver *s);
// Energies summed over ranks (kinetic0 is already global).
PetscErrorCode SolverEnergiesGlobal(const Solver *s, Energies *e);
// ContactStableDt with the node rows summed over ranks (same value as one rank).
PetscErrorCode SolverContactStableDt(const Solver *s, const ContactInterface &ci, const SphParticles &P, const FemBody &B, double *dt);

// Bond with the particles split over ranks: every rank holds every bar node
// (and its bond history); each node's stencil lists the owned particles
// within 2h of it, with the global Shepard weights. The concrete motion at
// the nodes is summed over ranks, so every rank evaluates the same node
// forces; each rank applies -w F to its own particles (no ghost forces).
// With one rank these call BondSetup / BondApply / BondWorkIncrement.
PetscErrorCode SolverBondSetup(Solver *s, const BondLaw &law, const BondParams &par, int nb, const int node[], const double tangent[],
                               const double area[]);
// Stencils of the owned particles from their reference positions (after migration).
PetscErrorCode SolverBondRestencil(Solver *s);
PetscErrorCode SolverBondApply(Solver *s, BondResult *res);
// This rank's share of the bond work increment (sums to BondWorkIncrement's).
PetscErrorCode SolverBondWorkIncrement(Solver *s, double dt, double *dW);

// Prints the MPI cost summary (rank count, halo, body reduce vs step).
PetscErrorCode SolverMpiReport(Solver *s, double wall);
