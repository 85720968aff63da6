// The run: stable step, interfaces, restart, the step loop with its
// recorders, monitor, safety checks and checkpoints, and run.json.
#include <petsctime.h>

#include <cmath>
#include <csignal>

#include "backend/cuda_backend.hpp"
#include "io/json_writer.hpp"
#include "io/model_report.hpp"
#include "io/options_check.hpp"
#include "io/output_dir.hpp"
#include "solver/solver.hpp"

namespace
{
volatile sig_atomic_t caught_signal = 0;
void OnSignal(int sig) { caught_signal = sig; } // SA_RESETHAND: a second signal takes the default action

// Collective: the signal any rank caught (every step on one rank; every 16
// steps on several, where it costs an allreduce).
int SignalSeen(const Solver *s)
{
  int sig = caught_signal;
  if (s->mpi.size > 1) {
    if (s->step % 16 != 0) return 0;
    if (ParMax(s->mpi, &sig, 1)) return 0;
  }
  return sig;
}

double Wall()
{
  PetscLogDouble t;
  PetscTime(&t);
  return t;
}

// Mean SPH neighbours per owned particle over all ranks, for throughput in
// pair interactions (tests/bench/mpi.sh compares peers with it): the host
// list's entries (within 2h + skin) and those inside the kernel support 2h
// (the pairs that contribute), both at the positions of the last list build:
// every rank's ghosts are current there, so the counts do not depend on the
// number of ranks.
// Returns -1s when the host lists are not built (the CUDA backend keeps its own).
PetscErrorCode MeanNeighbors(const Solver *s, double *in_list, double *in_support)
{
  const NeighborList &nl = s->nl;
  const SphParticles &P = s->P;
  PetscFunctionBeginUser;
  double c[3] = {0, 0, 0}; // owned particles, list entries, entries within 2h
  if (nl.n_owned == P.n_owned && (int)nl.offsets.size() == P.n_owned + 1) {
    const double r2 = 4.0 * s->sph.h * s->sph.h;
    c[0] = P.n_owned;
    c[1] = nl.offsets[P.n_owned];
    for (int i = 0; i < P.n_owned; ++i)
      for (int k = nl.offsets[i]; k < nl.offsets[i + 1]; ++k) {
        const int j = nl.indices[k];
        double d2 = 0;
        for (int d = 0; d < 3; ++d) d2 += (nl.x_build[3 * i + d] - nl.x_build[3 * j + d]) * (nl.x_build[3 * i + d] - nl.x_build[3 * j + d]);
        if (d2 < r2) c[2] += 1;
      }
  }
  PetscCall(ParSum(s->mpi, c, 3));
  *in_list = c[0] > 0 ? c[1] / c[0] : -1;
  *in_support = c[0] > 0 ? c[2] / c[0] : -1;
  PetscFunctionReturn(0);
}

PetscErrorCode WriteRunJson(Solver *s, const char *status, const std::string &message)
{
  JsonWriter w;
  PetscFunctionBeginUser;
  const double wall = Wall() - s->wall_start;
  long long ps[2] = {s->particle_steps, s->particle_steps0};
  PetscCall(ParSum(s->mpi, ps, 2));
  w.BeginObject();
  w.String("status", status);
  if (!message.empty()) w.String("message", message);
  w.Integer("steps", s->step).Number("time_s", s->t).Number("dt_s", s->dt).Number("dt_stable_s", s->dt_stable);
  w.String("dt_limiter", s->dt_limiter);
  w.Number("wall_time_s", wall).Integer("particle_steps", ps[0]);
  // the steps alone (set-up, interfaces and first records excluded): what the
  // peers of tests/bench/mpi.sh time
  if (s->step_loop_wall >= 0) w.Number("step_loop_wall_s", s->step_loop_wall);
  // throughput of this process: the steps it took (after a restart, not those before it)
  w.Number("particle_steps_per_s", wall > 0 ? (ps[0] - ps[1]) / wall : 0.0);
  w.BeginObject("restarts");
  w.Integer("count", (long long)s->restart_times.size());
  w.Numbers("times_s", s->restart_times.data(), (int)s->restart_times.size());
  w.Integer("steps_this_process", s->step - s->step0).Integer("particle_steps_this_process", ps[0] - ps[1]);
  w.EndObject();
  w.Number("energy_error", s->energy_error);
  double nb_list = -1, nb_support = -1;
  PetscCall(MeanNeighbors(s, &nb_list, &nb_support));
  if (nb_list >= 0) w.Number("sph_mean_neighbors", nb_support).Number("sph_mean_list_neighbors", nb_list);
  w.String("backend", s->set.backend == SOLVER_BACKEND_CUDA ? "cuda" : "host");
  // the penalty of each contact interface as the run used it
  w.BeginArray("contacts");
  for (size_t k = 0; k < s->contacts.size(); ++k) {
    const ContactParams &cp = s->contacts[k].par;
    static const char *const forms[] = {"mass", "bulk", "area"};
    w.BeginObject();
    w.String("body", s->bodies[s->contact_body[k]].body->name).String("stiffness", forms[cp.stiffness]);
    if (cp.stiffness == CONTACT_STIFFNESS_AREA) w.Number("pressure_stiffness_Pa_per_m", ContactAreaStiffness(cp)).Number("footprint_m", cp.footprint);
    else w.Number("penalty_scale", cp.scale);
    w.Number("friction", cp.mu).Number("damping", cp.damping);
    w.EndObject();
  }
  w.EndArray();
  SolverMassScalingJson(s, w); // "mass_scaling": the target and the mass added per body
  PetscCall(CudaBackendDescribeJson(s, w)); // CUDA backend: device, memory, rebuilds (nothing on the host backend)
  w.Integer("mpi_ranks", s->mpi.size);
  SolverRecordersDescribeJson(s, w); // "sections", "regions", "fragments"
  if (s->has_bond) {
    // The bond law the run used (bond_law.hpp): its envelope table and cyclic constants.
    const BondLaw &law = s->bond.law;
    w.BeginObject("bond_law");
    w.Numbers("slip_m", law.s, law.n).Numbers("tau_Pa", law.tau, law.n).Numbers("exponent", law.p, law.n);
    w.Number("k_unload_Pa_per_m", law.k_unload).Number("tau_gap_Pa", law.tau_gap);
    w.Integer("bonded_nodes", s->bond.nb);
    double area = 0;
    for (double a : s->bond.area) area += a;
    w.Number("bond_area_m2", area);
    w.EndObject();
  }
  w.String("petsc_version", PETSC_VERSION_MAJOR == 3 ? "3." + std::to_string(PETSC_VERSION_MINOR) + "." + std::to_string(PETSC_VERSION_SUBMINOR)
                                                       : "unknown");
  w.BeginObject("model");
  PetscCall(ModelDescribeJson(s->model, w));
  w.EndObject();
  w.EndObject();
  // While the run goes, run.json is padded with 4 KiB of white space: a full
  // disk can still take its last word ("failed") over its own blocks.
  const bool running = std::string(status) == "running";
  PetscCall(WriteFileAtomic(std::string(s->model->opt.output_dir) + "/run.json", w.str() + "\n" + (running ? std::string(4096, ' ') + "\n" : ""), true));
  PetscFunctionReturn(0);
}

PetscErrorCode Monitor(Solver *s)
{
  PetscFunctionBeginUser;
  const double wall = Wall() - s->wall_start, T = s->model->opt.final_time;
  const double frac = s->t / T;
  const double eta = frac > 0 ? wall * (1 - frac) / frac : 0;
  if (s->model->opt.specimen != SPECIMEN_BEAM)
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "step %8lld  t %.4e s  dt %.3e s  F_pull %9.3f kN  E_err %+.2e  wall %7.1f s  ETA %7.1f s\n",
                          s->step, s->t, s->dt, 1e-3 * s->pull_force, s->energy_error, wall, eta));
  else
    PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                          "step %8lld  t %.4e s  dt %.3e s  F %9.3f kN  u_mid %8.4f mm  E_err %+.2e  wall %7.1f s  ETA %7.1f s\n",
                          s->step, s->t, s->dt, 1e-3 * s->impact_force, 1e3 * s->midspan_disp, s->energy_error, wall, eta));
  PetscFunctionReturn(0);
}
} // namespace

void SolverCatchSignals()
{
  struct sigaction sa = {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

int SolverCaughtSignal() { return caught_signal; }

// The text of a caught error (PETSc's first message for it).
std::string ErrorText(PetscErrorCode ierr)
{
  const char *text = nullptr;
  char *specific = nullptr;
  PetscErrorMessage(ierr, &text, &specific);
  return specific && specific[0] ? specific : (text ? text : "unknown error");
}

PetscErrorCode SolverRun(Solver *s)
{
  Model *m = s->model;
  const CaseOptions *c = &m->opt;
  PetscErrorCode ierr_run = 0;
  std::string failure;
  const double t_end = c->final_time * (1 - 1e-12);
  double monitor_dt = 0, loop_start = 0;
  int interrupted = 0;

  PetscFunctionBeginUser;
  s->wall_start = Wall();
  // ---- time step: particles and elements first (the penalty interfaces are
  // sized for the step), then the interfaces' own limits are checked.
  s->contacts.clear();
  s->has_bond = false;
  PetscCall(SolverStableDt(s, &s->dt_stable, &s->dt_limiter));
  PetscCall(SolverMassScalingApply(s)); // -fem_mass_scaling_*: the cage's small elements, then the step again (mass_scaling.hpp)
  s->dt = s->set.dt_fixed > 0 ? s->set.dt_fixed : s->dt_stable;
  PetscCheck(s->dt <= s->dt_stable * (1 + 1e-12), PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-dt %g s exceeds the stable limit %g s (set by %s; safety factors -cfl %g, -sph_cfl %g)", s->set.dt_fixed, s->dt_stable,
             s->dt_limiter.c_str(), s->set.cfl, s->set.sph_cfl);
  PetscCall(SolverCreateInterfaces(s));
  {
    double d;
    std::string lim;
    PetscCall(SolverStableDt(s, &d, &lim));
    PetscCheck(s->dt <= d * (1 + 1e-12), PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-dt %g s exceeds the stable limit %g s of the %s",
               s->dt, d, lim.c_str());
  }

  // every option is read now (the CUDA backend's with the solver's), before anything is written
  PetscCall(OptionsCheckUsed(nullptr));
  // a restart continues the run of its checkpoint only with the same physics, and only forward
  if (s->set.restart[0]) PetscCall(SolverCheckpointCheck(s, s->set.restart));
  PetscCall(OutputDirCreate(c->output_dir, nullptr));
  PetscCall(FieldSeriesInit(&s->fields, c->output_dir));
  // From here every error (a failed write included) ends in run.json "failed"
  // with its message: RUN_TRY catches it and goes to the end.
#define RUN_TRY(call) \
  do { \
    ierr_run = (call); \
    if (ierr_run) { \
      failure = ErrorText(ierr_run); \
      goto stop; \
    } \
  } while (0)
  if (s->set.restart[0]) {
    PetscCall(SolverCheckpointRead(s, s->set.restart)); // a checkpoint that cannot be read leaves the folder as it was
    RUN_TRY(SolverRecordersOpen(s, s->t)); // history.csv and every recorder's files
    RUN_TRY(WriteRunJson(s, "running", ""));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "rcimpact: restarted from %s at step %lld, t = %g s\n", s->set.restart, s->step, s->t));
  } else {
    double ke[3];
    s->e = Energies();
    SolverKineticEnergy(s, ke);
    // MPI: the particles' part summed over ranks, the replicated bodies' once
    PetscCall(ParSum(s->mpi, &ke[0], 1));
    s->e.kinetic0 = ke[0] + ke[1] + ke[2];
    RUN_TRY(SolverRecordersOpen(s, -1));
    RUN_TRY(WriteRunJson(s, "running", ""));
    RUN_TRY(SolverRecordersStep(s, nullptr)); // first rows at t = 0
    RUN_TRY(SolverOutputCheck(s));
    RUN_TRY(SolverWriteFields(s));
    s->next_history = c->history_interval;
    s->next_field = c->field_interval > 0 ? c->field_interval : 2 * c->final_time;
    s->next_checkpoint = s->set.checkpoint_interval > 0 ? s->set.checkpoint_interval : 2 * c->final_time;
  }
  monitor_dt = s->set.monitor_interval > 0 ? s->set.monitor_interval : c->final_time / 50;
  if (s->next_monitor <= s->t) s->next_monitor = s->t + monitor_dt;
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "rcimpact: %s: %" PetscInt_FMT " particles, dt %.3e s (stable %.3e s, set by %s), %.0f steps to %g s\n",
                        c->case_name, m->n_particles, s->dt, s->dt_stable, s->dt_limiter.c_str(), std::ceil((c->final_time - s->t) / s->dt),
                        c->final_time));

  // ---- step loop. An error inside is caught so the last state is written
  // for inspection before the run stops.
  // CUDA backend: device state from the host arrays (after the restart and the first records)
  if (s->set.backend == SOLVER_BACKEND_CUDA) {
    RUN_TRY(CudaBackendSetup(s));
  }
  loop_start = Wall();
  while (s->t < t_end && (s->set.max_steps == 0 || s->step < s->set.max_steps)) {
    ierr_run = s->cuda ? CudaBackendStep(s) : SolverStep(s);
    const bool last = !(s->t < t_end && (s->set.max_steps == 0 || s->step < s->set.max_steps));
    if (!ierr_run && s->cuda) {
      // CUDA backend: bring back what the checks below read (this also reports a failed device step)
      unsigned need = SolverRecordersCudaNeed(s, last); // the history row, sections, regions, fragments
      if (s->step % s->set.dt_check_interval == 0) need |= CUDA_NEED_STABLE_DT;
      if (s->t >= s->next_field * (1 - 1e-9) || s->t >= s->next_checkpoint * (1 - 1e-9) || last) need |= CUDA_NEED_FIELDS;
      if (need) ierr_run = CudaBackendDownload(s, need);
    }
    if (ierr_run) {
      failure = ErrorText(ierr_run);
      if (s->cuda) (void)CudaBackendDownload(s, CUDA_NEED_INSPECT); // CUDA backend: the state where it stopped
      break;
    }
    if (s->step % s->set.dt_check_interval == 0) {
      double d;
      std::string lim;
      RUN_TRY(SolverStableDt(s, &d, &lim));
      s->dt_stable = d;
      if (s->set.dt_fixed == 0) {
        // Follow the stable step (elements shorten as they deform).
        if (d < s->dt || d > 1.02 * s->dt) s->dt = d, s->dt_limiter = lim;
      } else if (s->dt > d * (1 + 1e-12)) {
        char buf[256];
        std::snprintf(buf, sizeof(buf), "step %lld: -dt %.4e s now exceeds the stable limit %.4e s (set by %s)", s->step, s->dt, d,
                      lim.c_str());
        failure = buf;
        ierr_run = PETSC_ERR_NOT_CONVERGED;
        break;
      }
    }
    {
      // the recorders due now, in the list's order (history, sections,
      // regional energy, fragments at -fragment_times); one may stop the run
      // (the energy check after a history row)
      std::string stop;
      PetscCall(PetscLogEventBegin(s->ev_records, 0, 0, 0, 0));
      RUN_TRY(SolverRecordersStep(s, &stop));
      PetscCall(PetscLogEventEnd(s->ev_records, 0, 0, 0, 0));
      if (!stop.empty()) {
        failure = stop;
        ierr_run = PETSC_ERR_NOT_CONVERGED;
        break;
      }
    }
    // the last frame is written after the loop, with the fragment finder's labels
    if (!last && s->t >= s->next_field * (1 - 1e-9)) {
      RUN_TRY(SolverWriteFields(s));
      s->next_field += c->field_interval;
    }
    if (s->set.monitor && s->t >= s->next_monitor * (1 - 1e-9)) {
      PetscCall(Monitor(s));
      s->next_monitor += monitor_dt;
    }
    if (s->t >= s->next_checkpoint * (1 - 1e-9)) {
      RUN_TRY(SolverOutputCheck(s));
      RUN_TRY(SolverCheckpointWrite(s));
      RUN_TRY(SolverOutputCheck(s)); // the flush before the checkpoint
      s->next_checkpoint += s->set.checkpoint_interval;
    }
    if ((interrupted = SignalSeen(s))) break;
  }
  s->step_loop_wall = Wall() - loop_start;
  if (ierr_run) goto stop;
  if (interrupted) {
    // SIGTERM / SIGINT: a last checkpoint (where checkpointing is on), the
    // .part files closed whole, run.json "interrupted".
    const char *name = interrupted == SIGINT ? "SIGINT" : interrupted == SIGTERM ? "SIGTERM" : "a signal";
    const std::string ckpt = std::string(c->output_dir) + "/checkpoint.h5";
    const bool checkpoint = s->set.checkpoint_interval > 0;
    if (checkpoint) {
      if (s->cuda) RUN_TRY(CudaBackendDownload(s, CUDA_NEED_FIELDS | CUDA_NEED_HISTORY | CUDA_NEED_SECTIONS | CUDA_NEED_REGIONS));
      RUN_TRY(SolverCheckpointWrite(s));
    } else if (s->sections.on) RUN_TRY(SectionRecorderWrite(s, false));
    RUN_TRY(SolverOutputCheck(s));
    (void)HistoryClose(&s->history, false);
    (void)HistoryClose(&s->regions.out, false);
    (void)HistoryClose(&s->fragments.out, false);
    char buf[512];
    std::snprintf(buf, sizeof(buf), "interrupted by %s at step %lld, t = %.6e s; %s", name, s->step, s->t,
                  checkpoint ? ("continue with -restart " + ckpt).c_str() : "no checkpoint (-checkpoint_interval not set)");
    RUN_TRY(WriteRunJson(s, "interrupted", buf));
    SETERRQ(PETSC_COMM_WORLD, PETSC_ERR_USER, "%s", buf);
  }
  RUN_TRY(SolverRecordersFinish(s)); // last history, section and region rows, fragments at the end
  RUN_TRY(SolverOutputCheck(s));
  if (s->fields.times.empty() || s->fields.times.back() < s->t) RUN_TRY(SolverWriteFields(s));
  // every file complete and renamed into place before run.json says so
  RUN_TRY(SolverRecordersClose(s, true));
  RUN_TRY(WriteRunJson(s, s->t >= t_end ? "completed" : "stopped at -max_steps", ""));
#undef RUN_TRY
  {
    const double wall = Wall() - s->wall_start;
    long long ps = s->particle_steps - s->particle_steps0; // this process's; MPI: summed over ranks
    PetscCall(ParSum(s->mpi, &ps, 1));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "rcimpact: %lld steps to t = %.4e s in %.1f s (%.3e particle-steps/s), energy error %.2e\n",
                          s->step, s->t, wall, wall > 0 ? ps / wall : 0.0, s->energy_error));
    PetscCall(SolverMpiReport(s, wall)); // MPI: cost of the halo and the body-force allreduce
    PetscCall(CudaBackendReport(s));     // CUDA backend: memory, rebuilds, -cuda_timing table
  }
  PetscFunctionReturn(0);

stop:
  // Last fields for inspection (unless writing is what failed); the history
  // and recorders stay .part; run.json says why. Errors here are secondary.
  {
    if (s->step_loop_wall < 0 && loop_start > 0) s->step_loop_wall = Wall() - loop_start;
    const bool write_failed = ierr_run == PETSC_ERR_FILE_WRITE || ierr_run == PETSC_ERR_FILE_OPEN;
    std::string where = "";
    if (!write_failed && SolverWriteFields(s) == 0) where = " (last fields written to " + std::string(c->output_dir) + "/fields for inspection)";
    (void)HistoryClose(&s->history, false);
    (void)HistoryClose(&s->regions.out, false);
    (void)HistoryClose(&s->fragments.out, false);
    if (s->sections.on && !write_failed) (void)SectionRecorderWrite(s, false); // sections.h5.part
    const PetscErrorCode ej = WriteRunJson(s, "failed", failure);
    SETERRQ(PETSC_COMM_WORLD, ierr_run == PETSC_ERR_NOT_CONVERGED || !ierr_run ? PETSC_ERR_NOT_CONVERGED : ierr_run, "%s%s%s", failure.c_str(),
            where.c_str(), ej ? "; run.json could not be written either" : "");
  }
}
