// History rows, kinetic energy, field frames: what the solver records.
#include <cmath>

#include "backend/cuda_backend.hpp"
#include "solver/solver.hpp"

double SolverKineticEnergy(const Solver *s, double parts[3])
{
  // parts: concrete, steel (cage, supports, hold-downs), impactor.
  parts[0] = parts[1] = parts[2] = 0.0;
  // CUDA backend: the particle sum is reduced on the device
  if (!(s->cuda && CudaBackendConcreteKineticEnergy(s, &parts[0])))
    for (int i = 0; i < s->P.n_owned; ++i) {
      const double *v = &s->P.v[3 * i];
      parts[0] += 0.5 * s->P.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
  for (const BodyState &b : s->bodies) {
    double ke = 0;
    for (int i = 0; i < b.fb.nn; ++i) {
      const double *v = &b.v[3 * i];
      ke += 0.5 * b.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
    parts[b.body->kind == BODY_IMPACTOR ? 2 : 1] += ke;
  }
  return parts[0] + parts[1] + parts[2];
}

// Column names (with units) of history.csv, in the order of SolverHistoryRow;
// a tie or pull-out specimen appends its own (SpecimenColumns).
std::vector<std::string> SolverHistoryColumns(const Solver *s)
{
  std::vector<std::string> c = {"time_s",         "impact_force_N",     "impactor_disp_m",    "impactor_vel_mps", "midspan_disp_m",
          "reaction_left_N", "reaction_right_N",  "ke_concrete_J",      "ke_steel_J",       "ke_impactor_J",
          "internal_energy_J", "contact_work_J",  "hourglass_energy_J", "av_energy_J",      "as_energy_J",
          "bond_energy_J",  "external_work_J",    "total_energy_J",     "energy_error",     "dt_s",
          "support_settlement_left_m", "support_settlement_right_m"};
  if (s->model->opt.specimen != SPECIMEN_BEAM) {
    // Tie and pull-out (README, "Verification specimens"): end a is the bar end
    // at x < 0, b the tie's end at x > L; sections 0 and 1 are Model::measure_x.
    const char *more[] = {"pull_force_a_N", "pull_force_b_N", "pull_disp_a_m", "pull_disp_b_m", "bar_ux0_m",     "bar_ux1_m",
                          "conc_ux0_m",     "conc_ux1_m",     "slip0_m",       "slip1_m",       "bond_force_x_N", "plate_force_x_N"};
    c.insert(c.end(), std::begin(more), std::end(more));
  }
  return c;
}

namespace
{
// The specimen's columns of a history row (collective: the concrete end layers are summed over ranks).
PetscErrorCode SpecimenRow(Solver *s, std::vector<double> &row)
{
  const Model *m = s->model;
  PetscFunctionBeginUser;
  const BodyState &bar = s->bodies[m->cage];
  // Pulled ends: tension (the force pulling each end outward) and outward displacement.
  double u_end[2] = {0, 0}, n_end[2] = {0, 0};
  for (int i = 0; i < bar.fb.nn; ++i) {
    const int g = bar.pull_group.empty() ? -1 : bar.pull_group[i];
    if (g < 0) continue;
    u_end[g] += bar.x[3 * i] - bar.body->mesh.X[3 * i], n_end[g] += 1;
  }
  const double tension[2] = {-s->pull_reaction[0][0], m->n_pull_groups > 1 ? s->pull_reaction[1][0] : 0.0};
  const double disp[2] = {n_end[0] > 0 ? -u_end[0] / n_end[0] : 0.0, n_end[1] > 0 ? u_end[1] / n_end[1] : 0.0};
  // Bar sections and bond slip at the measuring sections.
  double ub[2] = {0, 0}, slip[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    for (int i : s->measure_node[k]) ub[k] += (bar.x[3 * i] - bar.body->mesh.X[3 * i]) / s->measure_node[k].size();
    for (int a : s->measure_bond[k]) slip[k] += s->bond.hist[a].s / s->measure_bond[k].size();
  }
  double fbond = 0;
  for (int a = 0; s->has_bond && a < s->bond.nb; ++a) fbond += s->bond.F[3 * (size_t)a];
  // Concrete: the first and last lattice layers along x.
  double cu[4] = {0, 0, 0, 0};
  const double dx = m->lattice.spacing[0], L = m->opt.beam_length;
  for (int p = 0; p < s->P.n_owned; ++p) {
    const double x0 = s->x0[3 * p];
    const int k = x0 < dx ? 0 : x0 > L - dx ? 1 : -1;
    if (k >= 0) cu[2 * k] += s->x[3 * p] - x0, cu[2 * k + 1] += 1;
  }
  PetscCall(ParSum(s->mpi, cu, 4));
  const double plate = m->plate >= 0 ? s->bodies[m->plate].interface_force[0] : 0.0;
  s->pull_force = tension[0];
  row.insert(row.end(), {tension[0], tension[1], disp[0], disp[1], ub[0], ub[1], cu[1] > 0 ? cu[0] / cu[1] : 0.0,
                         cu[3] > 0 ? cu[2] / cu[3] : 0.0, slip[0], slip[1], fbond, plate});
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode SolverRecordHistory(Solver *s)
{
  const Model *m = s->model;
  PetscFunctionBeginUser;
  // Impact force and reactions from the interface forces on the bodies: their
  // mean over the interval since the last row (impulse / time), or the last
  // step's value (-history_force instant; and the first row, which has no interval).
  const double span = s->t - s->last_history_t;
  const bool mean = s->set.history_force == HISTORY_FORCE_MEAN && s->last_history_t >= 0 && span > 0;
  auto force_z = [&](const BodyState &b) { return mean ? (b.impulse[2] - b.impulse_row[2]) / span : b.interface_force[2]; };
  s->impact_force = m->impactor >= 0 ? force_z(s->bodies[m->impactor]) : 0.0;
  s->reaction[0] = s->reaction[1] = 0;
  for (const BodyState &b : s->bodies)
    if (b.body->kind == BODY_SUPPORT || b.body->kind == BODY_HOLD_DOWN) {
      const double xc = b.body->cell_x0[0];
      s->reaction[xc < m->opt.x_mid ? 0 : 1] -= force_z(b);
    }
  for (BodyState &b : s->bodies)
    for (int d = 0; d < 3; ++d) b.impulse_row[d] = b.impulse[d];
  // Impactor: mass-weighted mean displacement and velocity, downward positive.
  double mu = 0, mv = 0, mt = 0;
  if (m->impactor >= 0) {
    const BodyState &imp = s->bodies[m->impactor];
    for (int i = 0; i < imp.fb.nn; ++i) {
      mu += imp.mass[i] * (imp.body->mesh.X[3 * i + 2] - imp.x[3 * i + 2]);
      mv -= imp.mass[i] * imp.v[3 * i + 2];
      mt += imp.mass[i];
    }
  }
  // Bottom face at midspan and over each support: the mean over each window's
  // intact particles; failed ones (a crack's band, debris) only when the whole
  // window has failed. Reduced over ranks: sums of displacement and count,
  // intact and all, per window.
  double win[3][4] = {};
  for (size_t k = 0; k < s->midspan_particles.size(); ++k) {
    const int p = s->midspan_particles[k];
    double *w = win[s->midspan_group[k]];
    const double u = s->x0[3 * p + 2] - s->x[3 * p + 2];
    if (s->failed[p] == 0.0) w[0] += u, w[1] += 1;
    w[2] += u, w[3] += 1;
  }
  PetscCall(ParSum(s->mpi, &win[0][0], 12));
  double u_win[3];
  for (int g = 0; g < 3; ++g) u_win[g] = win[g][1] > 0 ? win[g][0] / win[g][1] : win[g][3] > 0 ? win[g][2] / win[g][3] : 0.0;
  s->support_settlement[0] = u_win[1], s->support_settlement[1] = u_win[2];
  // Relative to the chord between the supports, at midspan (halfway between them).
  s->midspan_disp = u_win[0] - 0.5 * (u_win[1] + u_win[2]);
  double ke[3];
  SolverKineticEnergy(s, ke);
  double conc_ke = ke[0];
  PetscCall(ParSum(s->mpi, &conc_ke, 1));
  Energies e; // summed over ranks
  PetscCall(SolverEnergiesGlobal(s, &e));
  const double total = conc_ke + ke[1] + ke[2] + e.internal + e.hourglass + e.av + e.as + e.contact + e.bond;
  const double scale = std::fmax(std::fmax(e.kinetic0 + std::fabs(e.external), s->set.energy_error_ref_floor), 0.0);
  s->energy_error = (total - e.kinetic0 - e.external) / scale;
  std::vector<double> row = {s->t,
                                   s->impact_force,
                                   mt > 0 ? mu / mt : 0.0,
                                   mt > 0 ? mv / mt : 0.0,
                                   s->midspan_disp,
                                   s->reaction[0],
                                   s->reaction[1],
                                   conc_ke,
                                   ke[1],
                                   ke[2],
                                   e.internal,
                                   e.contact,
                                   e.hourglass,
                                   e.av,
                                   e.as,
                                   e.bond,
                                   e.external,
                                   total,
                                   s->energy_error,
                                   s->dt,
                                   s->support_settlement[0],
                                   s->support_settlement[1]};
  if (m->opt.specimen != SPECIMEN_BEAM) PetscCall(SpecimenRow(s, row));
  PetscCall(HistoryWriteRow(&s->history, row));
  s->last_history_t = s->t;
  PetscFunctionReturn(0);
}

// Copies the working arrays into the DMSwarm fields (for output and checkpoints).
PetscErrorCode SolverSyncToModel(Solver *s)
{
  DM sw = s->model->swarm;
  PetscFunctionBeginUser;
  PetscInt n;
  PetscCall(DMSwarmGetLocalSize(sw, &n));
  PetscCheck(n == s->np, PETSC_COMM_SELF, PETSC_ERR_PLIB, "swarm holds %d particles, the solver owns %d", (int)n, s->np);
  // the swarm fields a step changes (STATE rows of the particle-field table; FIXED ones are written at a migration or restart)
  for (int f = 0; f < PF_COUNT; ++f) {
    if (!PARTICLE_FIELDS[f].swarm || PARTICLE_FIELDS[f].kind != PF_STATE) continue;
    const char *name = ParticleSwarmName(f);
    const std::vector<double> &src = SolverField(s, f);
    PetscInt bs;
    double *a;
    PetscCall(DMSwarmGetField(sw, name, &bs, nullptr, (void **)&a));
    for (size_t i = 0; i < (size_t)n * bs; ++i) a[i] = src[i]; // owned particles (ghosts follow them in the arrays)
    PetscCall(DMSwarmRestoreField(sw, name, &bs, nullptr, (void **)&a));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SolverWriteFields(Solver *s)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_output, 0, 0, 0, 0));
  PetscCall(SolverSyncToModel(s));
  PetscCall(SolverSyncBodyElements(s)); // MPI: element states from the ranks that step them
  std::vector<BodyFieldView> views;
  for (const BodyState &b : s->bodies) views.push_back({b.body, b.x.data(), b.v.data(), b.stress.data(), b.eps_p.data()});
  // the fragment finder's labels when it ran at this time (always for the last frame)
  const FragmentRecorder &fr = s->fragments;
  const bool frag = fr.label_t == s->t && fr.label.size() == (size_t)s->np;
  PetscCall(FieldsWriteFrame(&s->fields, s->model, views, s->t, frag ? fr.label.data() : nullptr));
  PetscCall(EnergyBudgetRecord(s)); // the particle and cage state is current on the host at a frame
  PetscCall(PetscLogEventEnd(s->ev_output, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
