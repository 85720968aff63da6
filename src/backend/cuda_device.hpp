// Internal interface between the CUDA backend's host driver
// (cuda_backend.cpp: PETSc, options, messages, host-side contact search) and
// its device code (cuda_*.cu: allocations, transfers, kernels). Plain C++:
// no PETSc and no CUDA types here, so nvcc never sees PETSc or MPI headers.
// Every function returns 0 on success; otherwise nonzero with a message in
// CudaDevError(dev) (or in err for CudaDevCreate / CudaDevCount).
#pragma once

#include <cstddef>
#include <cstring>
#include <vector>

#include "coupling/bond_kern.hpp"
#include "coupling/contact_kern.hpp"
#include "fem/fem_body.hpp"
#include "material/concrete_model.hpp"
#include "sph/particle_fields.hpp"
#include "sph/sph_particles.hpp"

// Fixed capacities of the per-step scalar block (checked at setup).
enum { CUDA_MAX_BODIES = 16, CUDA_MAX_CONTACTS = 8 };

// Phases of a step whose kernels report RcStatus flags; the bit of a phase
// in CudaScalars::fatal_phases is 1 << phase. Kernels of a phase skip their
// work when an earlier phase (of this or an earlier step) failed, so the
// state stops where the host's would.
// Numbered in the order the step runs them (STEP_PHASES, solver/step_phases.hpp).
enum CudaPhase : int {
  CUDA_PHASE_RATES = 0,
  CUDA_PHASE_STRESS = 1,
  CUDA_PHASE_CONTACT0 = 2,                           // + interface index
  CUDA_PHASE_FEM0 = CUDA_PHASE_CONTACT0 + CUDA_MAX_CONTACTS, // + body index
  CUDA_PHASE_BOND = CUDA_PHASE_FEM0 + CUDA_MAX_BODIES,
  CUDA_PHASE_MOMENTUM = CUDA_PHASE_BOND + 1,
  CUDA_PHASE_PARTICLE_NAN = CUDA_PHASE_MOMENTUM + 1,
  CUDA_PHASE_NODE_NAN0 = CUDA_PHASE_PARTICLE_NAN + 1, // + body index
  CUDA_PHASE_COUNT = CUDA_PHASE_NODE_NAN0 + CUDA_MAX_BODIES
};
static_assert(CUDA_PHASE_COUNT <= 64, "phase bits must fit one 64-bit mask");

// Per-step scalars the host reads after a synchronisation (a plain copy of
// the device block). Energies follow the host Solver's Energies.
struct CudaScalars {
  // time
  double dt, dt_prev, dts, dtv, t;
  long long step;
  // cumulative energies (J), as Solver::e
  double internal, hourglass, av, as, contact, bond, external;
  // sums over the last completed step
  double interface_force[CUDA_MAX_BODIES][3]; // N, as BodyState::interface_force
  double interface_impulse[CUDA_MAX_BODIES][3]; // N s, cumulative: this rank's share of BodyState::impulse
  double contact_power[CUDA_MAX_CONTACTS];    // W, ContactResult::power of each interface
  double ke_concrete;                         // J, kinetic energy of the particles at v^{n+1/2}
  // maxima over the last completed step (as the bit patterns of non-negative doubles)
  unsigned long long max_d2_particle;              // |x - x_build|^2 of the particles, m^2
  unsigned long long max_v2_particle;              // |v|^2 of the particles, m^2/s^2
  unsigned long long max_d2_node[CUDA_MAX_BODIES]; // |x - x_build|^2 of each body's nodes
  unsigned long long max_v2_node[CUDA_MAX_BODIES];
  // status
  unsigned long long fatal_phases; // bit per CudaPhase that failed (a flag other than RC_STATUS_SINGULAR)
  int frozen;                      // 1 once a step failed: nothing runs until the host stops
  int paused;                      // 1 when the lists must be rebuilt before the next step (host service)
  int pause_reason;                // bit 0: neighbour lists, bit 1 + k: candidates of contact k
  long long fail_step;             // step and time of the failed step
  double fail_t;
  int phase_status[CUDA_PHASE_COUNT]; // OR of the flags of each phase within the failed (or last) step
  int phase_first[CUDA_PHASE_COUNT];  // smallest item index that set a flag (elements, particles, nodes)
};

// Host arrays of one body (FemBody with host pointers) and its interface.
struct CudaSetupBody {
  FemBody fb;
  int contact = -1; // index of the contact interface of this body, or -1
};

struct CudaSetupContact {
  ContactParams par;
  int body = -1;
  int nf = 0;
  const int *quad = nullptr;         // [4 nf] body node indices
  std::vector<double> face_min_mass; // [nf] lightest free node of each face (<= 0: rigid face)
};

struct CudaSetupBond {
  bool on = false;
  int body = -1; // the cage
  BondLaw law;
  BondParams par;
  int nb = 0;
  const int *node = nullptr;
  const double *t = nullptr, *area = nullptr, *k_perp = nullptr, *c_perp = nullptr;
  const int *nbr_start = nullptr, *nbr = nullptr;
  const double *w = nullptr;
  BondHist *hist = nullptr; // [nb] (read at setup, written by downloads)
  double *F = nullptr;      // [3 nb]
};

struct CudaSetup {
  int device = 0;
  bool graph = true;   // capture the step into a CUDA graph
  bool timing = false; // cudaEvent timing per phase (no graph, a sync per step)
  bool debug = false;  // synchronise and check after every launch (names the failing kernel)
  SphSettings sph;
  ConcreteParams concrete;
  double particle_size = 0, gravity = 0;
  double nl_radius = 0, nl_skin = 0; // neighbour-list radius (2h) and skin, m
  int np = 0;
  SphParticles P; // host arrays; scratch pointers (L, acc, ...) are those to fill on a scratch download (may be null)
  std::vector<CudaSetupBody> bodies;
  std::vector<CudaSetupContact> contacts;
  CudaSetupBond bond;
  std::vector<int> midspan; // particles whose x is brought back for the history
  // Section recorder, stress form: particles whose x, rho, stress, failed a
  // CUDA_DL_SECTIONS download brings back (gathered on the device, no full download).
  std::vector<int> section_particles;
  // Regional energy recorder: P.work (host) and the bodies' fb.work, where not
  // null, have device accumulators that the stress kernels add to.
  CudaScalars init; // t, dt, dt_prev, step and energies to start from
  // Several MPI ranks (halo.hpp): the step runs in two parts around the host's
  // exchanges (no graph); the replicated bodies' energy terms and the bond's
  // node part of the work and interface force are counted with body_share
  // (1 on rank 0, 0 elsewhere) so that the sums over ranks count them once.
  bool mpi = false;
  double body_share = 1.0;
};

// Candidate lists of one contact interface, built on the host
// (ContactCandidatesBuild), with the node-side gather list derived from them.
struct CudaContactCandidates {
  std::vector<int> particle, start, face; // CSR as ContactInterface
  // For each body node, the (candidate, face, corner) triples that touch it,
  // ordered by candidate: the node sums its forces in the host's order.
  std::vector<int> node_start;            // [nn + 1]
  std::vector<int> node_cand, node_face, node_corner;
};

// One active pair as ContactActive (for the host's ContactStableDt).
struct CudaContactPair {
  int p, face;
  double N[4], F[3], k;
};

// What a download brings back (bits).
enum : unsigned {
  CUDA_DL_BODIES = 1u << 0,    // bodies x, v (history, stable dt)
  CUDA_DL_MIDSPAN = 1u << 1,   // z and failed flag of the midspan particles (history)
  CUDA_DL_PARTICLES = 1u << 2, // particle state, the STATE rows on the device (particle_fields.hpp): x, v, rho, stress, hist, damage, failed, work
  CUDA_DL_BODY_STATE = 1u << 3, // bodies f, stress, eps_p, hg; bond hist and F
  CUDA_DL_SCRATCH = 1u << 4,   // per-step particle arrays that survive the step: acc, fext, vol
  CUDA_DL_X = 1u << 5,         // particle positions only (host contact search)
  CUDA_DL_SECTIONS = 1u << 6,  // section recorder: its particles' x, rho, stress, failed; every body's cell stress
  CUDA_DL_WORK = 1u << 7,      // stress-work accumulators (particles, body cells); CUDA_DL_PARTICLES and _BODY_STATE include them
  CUDA_DL_ALL = 0xffu,
  CUDA_DL_WORK_ZERO = 1u << 8, // after the copies, zero the work accumulators on the device (not in CUDA_DL_ALL)
  CUDA_DL_ACC = 1u << 9        // SPH accelerations of the last step (section recorder, force form)
};

// A non-negative double from its bit pattern (the maxima of CudaScalars).
inline double CudaBitsToDoubleHost(unsigned long long b)
{
  double x;
  std::memcpy(&x, &b, sizeof(x));
  return x;
}

struct CudaDev;

int CudaDevCount(int *count, char *err, size_t len);
int CudaDevCreate(const CudaSetup &setup, CudaDev **dev, char *err, size_t len);
void CudaDevDestroy(CudaDev *dev);
const char *CudaDevError(const CudaDev *dev);
// Device name, memory in use by the backend (bytes), its peak, total on the card.
void CudaDevInfo(const CudaDev *dev, char *name, size_t len, size_t *bytes, size_t *peak, size_t *card_total);
size_t CudaDevNeighborPairs(const CudaDev *dev);

// The step t^n -> t^{n+1} uses this dt (kept on the device between calls).
int CudaDevSetDt(CudaDev *dev, double dt);
// Rebuilds the neighbour lists at the current positions (synchronises) and
// records the build positions for the rebuild checks.
int CudaDevBuildNeighbors(CudaDev *dev);
// Replaces the candidates of contact k; records the body's node positions.
int CudaDevSetContactCandidates(CudaDev *dev, int k, const CudaContactCandidates &c);
// Plans the launch grids and reduction slots for the current candidate
// counts (after any rebuild; CudaDevStep does it when needed).
int CudaDevPlan(CudaDev *dev);
// Clears the pause flag after the host rebuilt what it asked for.
int CudaDevClearPause(CudaDev *dev);
// Enqueues one step (graph launch, or the kernels one by one).
int CudaDevStep(CudaDev *dev);
// Waits for the device and copies the scalar block.
int CudaDevSync(CudaDev *dev, CudaScalars *out);
// Copies device arrays into the host arrays named at setup (synchronises).
int CudaDevDownload(CudaDev *dev, unsigned what);
// Active pairs of contact k at the last step, in candidate order.
int CudaDevContactPairs(CudaDev *dev, int k, std::vector<CudaContactPair> *pairs);
// ---- several MPI ranks, one GPU each (the host side is cuda_backend.cpp)
//
// Particles [0, n_owned) are owned, [n_owned, n_total) ghosts (the left
// neighbour's first, then the right one's, as halo.cpp). Set after every
// ghost-set build; the device arrays grow (keeping their contents) when
// n_total exceeds their capacity.
struct CudaParticleSet {
  int n_owned = 0, n_total = 0;
  SphParticles P{};          // host arrays [n_total] that downloads write ([0, n_owned)) and uploads read
  bool upload_state = false; // owned state from P (after a migration); else the device keeps its own
  const std::vector<int> *send[2] = {nullptr, nullptr}; // owned indices sent to the left / right neighbour
  int nrecv[2] = {0, 0};
  // with upload_state: the lists that follow the owned numbering
  std::vector<int> midspan, section_particles;
  const int *bond_nbr_start = nullptr, *bond_nbr = nullptr; // bond stencils over the owned particles (bond on)
  const double *bond_w = nullptr;
};
int CudaDevSetParticles(CudaDev *dev, const CudaParticleSet &ps);

// Ghost fields (the halo column of sph/particle_fields.hpp): RATES x, v,
// mass, rho (before the rates pass); MOMENTUM rho, stress, failed, cs, avf and,
// with the corrected form, A^-1 (before the momentum pass). Stride: doubles
// per particle.
enum CudaHaloKind : int { CUDA_HALO_RATES = 0, CUDA_HALO_MOMENTUM = 1 };
int CudaDevHaloStride(const CudaDev *dev, int kind);
// Gathers the send lists' fields into to_left [send[0] x stride] and to_right
// (host), after the work queued so far (synchronises).
int CudaDevHaloPack(CudaDev *dev, int kind, double *to_left, double *to_right);
// Writes the neighbours' fields into the ghost slots (queued on the stream).
int CudaDevHaloUnpack(CudaDev *dev, int kind, const double *from_left, const double *from_right);
// The step in two parts: part 1 runs up to the contact forces, then brings
// back into *mid (synchronises) the partial sums that the ranks add up: each
// contact body's node contact forces [3 nn] (interface order), then the
// bond's concrete displacement and velocity at each bar node [6 nb]. Part 2
// takes the sums over ranks and runs the rest of the step.
int CudaDevStepPart1(CudaDev *dev, std::vector<double> *mid);
int CudaDevStepPart2(CudaDev *dev, const std::vector<double> &mid);

// Accumulated per-phase times (ms) since the last call, names and count;
// zero calls when timing is off. Resets the accumulators.
int CudaDevTimings(CudaDev *dev, std::vector<const char *> *names, std::vector<double> *ms, long long *steps);
