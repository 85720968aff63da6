// The explicit solver: central difference (leapfrog) for the SPH particles
// and the Hex8 nodes together, with lumped masses and one time step.
//
// Step n (positions x^n, velocities v^{n-1/2}, stresses at n-1), the phases
// of STEP_PHASES (solver/step_phases.hpp), which the CUDA step walks too:
//   neighbour lists (rebuilt when a particle moved more than skin/2)
//   SPH rates L, drho from v^{n-1/2}; rho^n; concrete stress to n
//   contact forces; Hex8 internal forces (stress to n); sums over ranks;
//   bond forces; SPH acceleration
//   v^{n+1/2} = v^{n-1/2} + dt a^n  (fixed dofs held);  x^{n+1} = x^n + dt v^{n+1/2}
//   work of the interface and external forces over the step; recorders.
// The host backend keeps its working arrays here (the DMSwarm and the body
// arrays of the Model are brought up to date for output and checkpoints).
#pragma once

#include <petsclog.h>

#include <string>
#include <vector>

#include "backend/cuda_backend.hpp"
#include "coupling/bond_host.hpp"
#include "coupling/contact_host.hpp"
#include "fem/fem_mass_scaling.hpp"
#include "io/field_writer.hpp"
#include "io/history_writer.hpp"
#include "model/model.hpp"
#include "solver/fragments.hpp"
#include "solver/halo.hpp"
#include "solver/mass_scaling.hpp"
#include "solver/energy_budget.hpp"
#include "solver/region_energy.hpp"
#include "solver/section_recorder.hpp"
#include "sph/neighbor_list.hpp"
#include "sph/sph_host_cluster.hpp"
#include "sph/particle_fields.hpp"
#include "sph/sph_particles.hpp"

struct SolverSettings {
  double cfl;              // safety factor on the element, contact and bond limits
  double sph_cfl;          // safety factor on the particle limit h / (c + |v|)
  double dt_fixed;         // -dt (0: from the stable limit)
  int dt_check_interval;   // steps between stable-dt checks
  double gravity;          // m/s^2, along -z
  double skin_factor;      // neighbour skin / spacing
  double energy_error_max; // stop above this relative energy error
  double energy_error_ref_floor; // J: floor of the energy scale of the error (avoids 0/0 before impact)
  PetscBool monitor;       // -rc_monitor
  double monitor_interval; // simulated seconds between monitor lines
  double checkpoint_interval;       // simulated seconds (0 = none)
  char restart[PETSC_MAX_PATH_LEN]; // -restart FILE
  PetscInt max_steps;      // stop after this many steps (0 = no limit): for tests and benchmarks
  PetscBool bond;          // -bond (on): bar-concrete bond
  int backend;             // -backend host|cuda (SolverBackend)
  double midspan_window;   // m: half-width of the bottom-face window of the midspan displacement
  int history_force;       // -history_force mean|instant (HistoryForce)
};

// The parameters of the solver's modules as the options give them, read once
// at SolverCreate (SolverOptionsFromOptions; -help reads them the same way
// and stops). What depends on the time step or the lattice (penalty
// stiffnesses, contact radii, the search margin's default) is sized later,
// when the interfaces are created (SolverCreateInterfaces).
struct SolverOptions {
  double hg_coef = 0.1;       // -fem_hourglass (fem/fem_options.hpp)
  FemMassScalingOptions mass_scaling; // -fem_mass_scaling_* (fem/fem_mass_scaling.hpp)
  ContactParams contact[4]{}; // by BodyKind: -contact_*, then the body's prefix (-impactor_contact_*, ...); the cage's unused
  BondLaw bond_law{};         // -bond_law and its -bond_* options (read with -bond 0 too)
  BondParams bond{};          // -bond_tie*
  CudaOptions cuda;           // -cuda_* (with -backend cuda)
};

// What the force columns of history.csv hold (-history_force): the mean over
// the interval since the previous row (impulse / interval: a box filter that
// cannot alias the penalty contact's oscillations of a few steps, as a load
// cell's finite bandwidth does not), or the value at the row's step.
enum HistoryForce : int { HISTORY_FORCE_MEAN = 0, HISTORY_FORCE_INSTANT = 1 };

// Where the step runs (-backend): the host loops, or the CUDA backend
// (backend/cuda_backend.hpp), which keeps its state on one GPU per rank.
enum SolverBackend : int { SOLVER_BACKEND_HOST = 0, SOLVER_BACKEND_CUDA = 1 };

struct BodyState {
  Body *body = nullptr;
  std::vector<double> x, v, f, stress, eps_p, hg, vol0, mass;
  std::vector<int> fixed;
  std::vector<int> pull_group; // [nn] or empty: Body::pull_group (prescribed motion of the pulled bar ends)
  std::vector<double> work; // [ne] cage only, while the regional energy recorder runs: stress work of the interval, J
  std::vector<double> work_total; // [ne] cage only, likewise: the stress work of the intervals recorded so far, J
  std::vector<int> quads; // boundary faces, 4 nodes each, outward
  FemBody fb{};
  // Sums of the interface forces on this body at the last step (N).
  double interface_force[3] = {0, 0, 0};
  // Their impulse, sum over the steps of interface_force * dtv (the kick's
  // time; N s), summed over ranks, and its value at the last history row.
  double impulse[3] = {0, 0, 0}, impulse_row[3] = {0, 0, 0};
  // Elements this rank steps and counts in the recorders, [own_begin, own_end)
  // (halo.hpp, SolverBodyOwnership): the host backend splits each body's
  // elements over the ranks; the CUDA backend steps them all on every rank
  // and rank 0 counts them.
  int own_begin = 0, own_end = 0;
};

// Cumulative energies (J).
struct Energies {
  double kinetic0 = 0;   // initial kinetic energy
  double internal = 0;   // stress work of concrete and steel (from the stress power)
  double hourglass = 0;  // Hex8 hourglass energy
  double av = 0;         // artificial-viscosity dissipation
  double as = 0;         // work taken by the artificial stress
  double contact = 0;    // energy stored and dissipated in contact (minus the work of contact forces)
  double bond = 0;       // energy of the bond interface
  double external = 0;   // work of gravity
};

// The Solver is made of parts, each a struct of its own (a function that
// needs only one part takes only that part): the state a step changes, the
// interfaces between the concrete and the bodies, the clock, the recorders
// (and their list, RecorderList), the parallel layer (ParComm), the backend.

// The concrete particles and the Hex8 bodies as the step changes them (the
// checkpoint's state; the DMSwarm and the bodies of the Model are brought up
// to date from it for output and checkpoints).
struct SolverState {
  // Concrete particles (host working arrays; SphParticles points into them).
  int np = 0;
  // One std::vector<double> per row of the particle-field table
  // (sph/particle_fields.hpp), [comps (np + ghosts)]: x, v, x0, ..., among
  // them work, the stress work of the current regional-energy interval, J
  // (region_energy.hpp), and work_total, that of the intervals recorded so
  // far, J (energy_budget.hpp).
#define RC_PF_SOLVER_MEMBER(m, ...) std::vector<double> m;
  RC_PARTICLE_FIELDS(RC_PF_SOLVER_MEMBER)
#undef RC_PF_SOLVER_MEMBER
  SphParticles P{};
  NeighborList nl;
  SphClusterWork cluster_work; // host SIMD momentum pass (sph_host_cluster.hpp)
  double particle_size = 0; // m, for the concrete model's regularisation

  std::vector<BodyState> bodies; // same order as model->bodies
  SolverMassScaling mass_scaling; // what mass scaling did to the bodies at the start (solver/mass_scaling.hpp)
};

// The interfaces: penalty contact of each body with the concrete, the
// bar-concrete bond.
struct SolverInterfaces {
  std::vector<ContactInterface> contacts;
  std::vector<int> contact_body; // body index of each contact interface
  BondInterface bond;
  bool has_bond = false;
};

// Time, the step and the energy ledger.
struct SolverClock {
  // dt: the step t^n -> t^{n+1} about to be taken; dt_prev: t^{n-1} -> t^n
  // (stress increments cover it); velocities advance by their mean.
  double t = 0, dt = 0, dt_prev = 0, dt_stable = 0;
  long long step = 0;
  std::string dt_limiter; // what sets the stable step
  Energies e;             // this rank's share (SolverEnergiesGlobal sums them)
  double energy_error = 0;
};

// What the recorders keep: the measured quantities of the history rows, the
// writers, the times the next output is due.
struct SolverRecorders {
  std::vector<int> midspan_particles; // bottom-face particles measured: the midspan window and over each support
  std::vector<int> midspan_group;     // of each: 0 midspan window, 1 over the left support, 2 over the right one
  double impact_force = 0;           // N, upward on the impactor
  double midspan_disp = 0;           // m, downward, relative to the supports, at the last history row
  double support_settlement[2] = {0, 0}; // m, downward, of the beam's bottom over the left/right support
  double reaction[2] = {0, 0};       // N, upward on the beam from left/right supports + hold-downs
  // Tie and pull-out specimens: the force the prescribed motion applied to
  // each pull group's nodes at the last step (N; R = m a - f, summed over the
  // group), the bar nodes and bond nodes of the two measuring sections
  // (Model::measure_x), and the pulled end's tension at the last history row.
  double pull_reaction[2][3] = {{0, 0, 0}, {0, 0, 0}};
  std::vector<int> measure_node[2], measure_bond[2];
  double pull_force = 0;
  HistoryWriter history;
  FieldSeries fields;
  SectionRecorder sections;   // DIR/sections.h5 (section_recorder.hpp)
  RegionRecorder regions;     // DIR/regions.csv (region_energy.hpp)
  EnergyBudget budget;        // DIR/energy.csv (energy_budget.hpp)
  FragmentRecorder fragments; // DIR/fragments.csv (fragments.hpp)
  double last_history_t = -1; // time of the last history row (rows are strictly increasing in time)
  double next_history = 0, next_field = 0, next_monitor = 0, next_checkpoint = 0;
};

// The run's bookkeeping: wall clock, throughput, restarts.
struct SolverRunInfo {
  double wall_start = 0;
  double step_loop_wall = -1; // s in the step loop of this run (-1 before it ends), for run.json
  long long particle_steps = 0;
  // Restarts (checkpoint.cpp): the times of every restart of this run, and the
  // step and particle-step counts this process started from (for run.json's throughput).
  std::vector<double> restart_times;
  long long step0 = 0, particle_steps0 = 0;
};

struct Solver : SolverState, SolverInterfaces, SolverClock, SolverRecorders, SolverRunInfo {
  Model *model = nullptr;
  SolverSettings set{};
  SolverOptions opt;
  SphSettings sph{};
  ConcreteParams concrete{};

  ParComm mpi; // ranks, slab, ghosts: the parallel layer (parallel/par_comm.hpp; the solver's use of it: halo.hpp)

  PetscLogEvent ev_neighbors, ev_rates, ev_stress, ev_momentum, ev_contact, ev_bond, ev_fem, ev_integrate, ev_output;
  PetscLogEvent ev_reduce, ev_records; // body-force sum over ranks; per-step history and recorders

  // CUDA backend state (backend/cuda_backend.cpp) while -backend cuda runs; null otherwise.
  void *cuda = nullptr;

  // Test hook (host backend): called every step right after the interface
  // forces are zeroed, it may add forces to fext (N). Their work is not in
  // the energy balance. Null in every run of the program.
  PetscErrorCode (*external_load)(Solver *s, void *ctx) = nullptr;
  void *external_load_ctx = nullptr;
};

// Reads the solver's options once: its settings (the particle ones from the
// case's -sph_* options), the hourglass, contact (every body prefix), bond
// and CUDA (with -backend cuda) options. help: -help, which
// reads every module's options, and the recorders', so that all are listed.
PetscErrorCode SolverOptionsFromOptions(const CaseOptions *c, PetscBool help, SolverSettings *set, SolverOptions *opt);
PetscErrorCode SolverCreate(Model *m, Solver *s);
// Runs to -final_time (or -max_steps), writing histories, fields, checkpoints and run.json.
PetscErrorCode SolverRun(Solver *s);
PetscErrorCode SolverDestroy(Solver *s);

// Internals shared by the solver's files.
PetscErrorCode SolverCreateInterfaces(Solver *s);
PetscErrorCode SolverStep(Solver *s);
PetscErrorCode SolverStableDt(Solver *s, double *dt, std::string *limiter);
PetscErrorCode SolverRecordHistory(Solver *s);
PetscErrorCode SolverSyncToModel(Solver *s);
PetscErrorCode SolverWriteFields(Solver *s);
// Column names of history.csv (recorders.cpp).
std::vector<std::string> SolverHistoryColumns(const Solver *s);

// A recorder of the run (recorder_hooks.cpp holds the list, in the order the
// run loop walks it): when it is on, when a row is due (from the clock and
// its own next time), what the backend must bring back before it records
// (needs: CUDA_NEED_* bits, backend/cuda_backend.hpp), and its files' life:
// open (resume_time >= 0 at a restart, as HistoryOpen), record (the row, and
// its next time; in the step loop stop is set, and a recorder may fill it
// with the reason to end the run), finish (the last row at the end of the
// run, unless there is one at this time), close (renamed into place with
// success). Null: nothing to do.
struct Recorder {
  const char *name;
  unsigned needs;
  bool (*on)(const Solver &s);
  bool (*due)(const Solver &s);
  PetscErrorCode (*open)(Solver *s, double resume_time);
  PetscErrorCode (*record)(Solver *s, std::string *stop);
  PetscErrorCode (*finish)(Solver *s);
  PetscErrorCode (*close)(Solver *s, bool success);
};
const std::vector<Recorder> &SolverRecorderList();
// Section, regional-energy and fragment recorders: options and set-up (SolverCreate).
PetscErrorCode SolverRecordersSetup(Solver *s);
// Every recorder's open (a fresh run first removes what an earlier run left).
PetscErrorCode SolverRecordersOpen(Solver *s, double resume_time);
// The rows due at the current time, in the list's order (stop: see Recorder;
// null for the first rows at t = 0); stops at the first recorder that sets it.
PetscErrorCode SolverRecordersStep(Solver *s, std::string *stop);
// The last rows at the end of the run and the fragment finder; then, with
// success, the files renamed into place (sections.h5 written).
PetscErrorCode SolverRecordersFinish(Solver *s);
PetscErrorCode SolverRecordersClose(Solver *s, bool success);
// What the recorders need from the CUDA backend now (CUDA_NEED_* bits of the
// recorders that are on and due, or of all that are on at the last step).
unsigned SolverRecordersCudaNeed(const Solver *s, bool last);
// Collective: a failed write of the history, regions or fragments stops the run.
PetscErrorCode SolverOutputCheck(Solver *s);
void SolverRecordersDescribeJson(const Solver *s, JsonWriter &w);
PetscErrorCode SolverCheckpointWrite(Solver *s);
PetscErrorCode SolverCheckpointRead(Solver *s, const char file[]);
// Before anything is written: the checkpoint's fingerprint (every option that
// changes the physics or the model, and the commit) must equal this run's, and
// -final_time must be after the checkpoint's time; else refused, naming the differences.
PetscErrorCode SolverCheckpointCheck(Solver *s, const char file[]);
// SIGTERM and SIGINT (also forwarded by mpiexec) end the step loop cleanly: a
// last checkpoint where checkpointing is on, the .part files closed whole,
// run.json "interrupted" (run.cpp). A second signal kills at once.
void SolverCatchSignals();
int SolverCaughtSignal(); // the signal number, 0 if none
double SolverKineticEnergy(const Solver *s, double parts[3]);
// Points s->P at the working arrays (n_owned = n_total = s->np).
void SolverPointParticles(Solver *s);
