// Regional energy recorder (see region_energy.hpp).
#include "solver/region_energy.hpp"

#include <cmath>

#include "io/json_writer.hpp"
#include "solver/recorder_kern.hpp"
#include "solver/solver.hpp"

PetscErrorCode RegionIntervalFromOptions(const CaseOptions *c, double *interval)
{
  PetscFunctionBeginUser;
  *interval = c->history_interval;
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Regional energy recorder (DIR/regions.csv)", "rcimpact");
  PetscCall(PetscOptionsReal("-region_interval", "Time between rows of regions.csv (s); 0: no regional energy recorder", "", *interval,
                             interval, nullptr));
  PetscOptionsEnd();
  PetscCheck(*interval >= 0 && std::isfinite(*interval), PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-region_interval %g: expected >= 0 s (0: off)", *interval);
  PetscFunctionReturn(0);
}

void RegionTakeWork(int n, double *w, const double *x0, double dx, double x_i, double dE[2], double net[2])
{
  for (int q = 0; q < n; ++q) {
    const double raw = w[q], W = RegionTakePositiveWork(&w[q]);
    const double x = x0[3 * (size_t)q], f = RegionLeftFraction(x - 0.5 * dx, x + 0.5 * dx, x_i);
    dE[0] += f * W, dE[1] += (1.0 - f) * W;
    if (net) net[0] += f * raw, net[1] += (1.0 - f) * raw;
  }
}

void RegionTakeWorkCells(int n, double *w, const double *left, double dE[2], double net[2])
{
  for (int q = 0; q < n; ++q) {
    const double raw = w[q], W = RegionTakePositiveWork(&w[q]);
    dE[0] += left[q] * W, dE[1] += (1.0 - left[q]) * W;
    if (net) net[0] += left[q] * raw, net[1] += (1.0 - left[q]) * raw;
  }
}

std::vector<std::string> RegionColumns() { return {"time_s", "E_left_J", "E_right_J", "E_n_J", "E_f_J", "Ebar_n_J_per_m", "Ebar_f_J_per_m"}; }

PetscErrorCode RegionRecorderSetup(Solver *s)
{
  const CaseOptions *c = &s->model->opt;
  RegionRecorder &r = s->regions;
  PetscFunctionBeginUser;
  PetscCall(RegionIntervalFromOptions(c, &r.interval));
  r.on = r.interval > 0;
  r.x_i = c->x_impact, r.x_L = c->x_left_support, r.x_R = c->x_right_support;
  const double aL = r.x_i - r.x_L, aR = r.x_R - r.x_i;
  // equal spans (e = 0, to round-off of the inputs): the right side
  r.near = aL < aR - 1e-9 * (aL + aR) ? 0 : 1;
  r.a_n = r.near ? aR : aL;
  r.a_f = r.near ? aL : aR;
  r.particle_dx = s->model->lattice.spacing[0];
  r.cell_left.clear();
  if (s->model->cage >= 0) {
    const Body *B = s->bodies[s->model->cage].body;
    for (int e = 0; e < B->mesh.ne(); ++e) {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (int I = 0; I < 8; ++I) {
        const double x = B->mesh.X[3 * (size_t)B->mesh.conn[8 * e + I]];
        lo = std::fmin(lo, x), hi = std::fmax(hi, x);
      }
      r.cell_left.push_back(RegionLeftFraction(lo, hi, r.x_i));
    }
  }
  r.E[0] = r.E[1] = 0.0;
  r.W_net[0] = r.W_net[1] = 0.0;
  r.next = 0, r.last_t = -1;
  PetscFunctionReturn(0);
}

PetscErrorCode RegionRecorderRecord(Solver *s)
{
  RegionRecorder &r = s->regions;
  PetscFunctionBeginUser;
  double dE[4] = {0.0, 0.0, 0.0, 0.0}; // positive left, right; net left, right
  // the energy budget's cumulative works (energy_budget.hpp) before the interval's are taken
  for (int q = 0; q < s->np; ++q) s->work_total[q] += s->work[q];
  if (s->model->cage >= 0) {
    BodyState &b = s->bodies[s->model->cage];
    for (size_t e = 0; e < b.work.size(); ++e) b.work_total[e] += b.work[e];
  }
  RegionTakeWork(s->np, s->work.data(), s->x0.data(), r.particle_dx, r.x_i, dE, dE + 2);
  if (s->model->cage >= 0) {
    BodyState &b = s->bodies[s->model->cage];
    double dc[4] = {0.0, 0.0, 0.0, 0.0};
    // MPI: each cell on the one rank that counts it (SolverBodyOwnership)
    if (!b.work.empty()) RegionTakeWorkCells(b.own_end - b.own_begin, b.work.data() + b.own_begin, r.cell_left.data() + b.own_begin, dc, dc + 2);
    for (int k = 0; k < 4; ++k) dE[k] += dc[k];
  }
  PetscCall(ParSum(s->mpi, dE, 4));
  r.E[0] += dE[0], r.E[1] += dE[1];
  r.W_net[0] += dE[2], r.W_net[1] += dE[3];
  const double En = r.E[r.near], Ef = r.E[1 - r.near];
  PetscCall(HistoryWriteRow(&r.out, {s->t, r.E[0], r.E[1], En, Ef, En / r.a_n, Ef / r.a_f}));
  r.last_t = s->t;
  PetscFunctionReturn(0);
}

void RegionRecorderDescribeJson(const Solver *s, JsonWriter &w)
{
  const RegionRecorder &r = s->regions;
  w.BeginObject("regions");
  w.Bool("on", r.on);
  w.Number("x_i", r.x_i).Number("x_L", r.x_L).Number("x_R", r.x_R).Number("a_n", r.a_n).Number("a_f", r.a_f);
  w.String("near_side", r.near ? "right" : "left");
  w.String("units", "m");
  if (r.on) {
    w.String("file", "regions.csv");
    w.Number("interval_s", r.interval);
    w.Number("E_left_J", r.E[0]).Number("E_right_J", r.E[1]);
    w.Number("W_net_left_J", r.W_net[0]).Number("W_net_right_J", r.W_net[1]);
  }
  w.EndObject();
}
