// Fragment finder (see fragments.hpp).
#include "solver/fragments.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "io/json_writer.hpp"
#include "solver/solver.hpp"

PetscErrorCode FragmentSettingsFromOptions(const CaseOptions *c, double fail_damage, FragmentSettings *s)
{
  PetscFunctionBeginUser;
  s->damage = fail_damage;
  s->velocity_tol = 0.5; // m/s, see fragments.hpp
  char list[4096] = "";
  PetscOptionsBegin(PETSC_COMM_WORLD, nullptr, "Fragment finder (DIR/fragments.csv)", "rcimpact");
  PetscCall(PetscOptionsString("-fragment_times", "Times at which to look for fragments besides the end of the run (s), t1,t2,...", "",
                               list, list, sizeof(list), nullptr));
  PetscCall(PetscOptionsReal("-fragment_damage", "Damage at which a particle no longer connects its neighbours (default -sph_fail_damage)",
                             "", s->damage, &s->damage, nullptr));
  PetscCall(PetscOptionsReal("-fragment_velocity_tol", "Speed relative to the main body above which a detached piece is a fragment (m/s)", "",
                             s->velocity_tol, &s->velocity_tol, nullptr));
  PetscOptionsEnd();
  s->times.clear();
  for (const char *p = list; *p;) {
    char *end;
    const double t = std::strtod(p, &end);
    PetscCheck(end != p && (*end == ',' || *end == '\0') && t >= 0 && std::isfinite(t), PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
               "-fragment_times %s: expected times >= 0 s separated by commas", list);
    s->times.push_back(t);
    p = *end ? end + 1 : end;
  }
  std::sort(s->times.begin(), s->times.end());
  PetscCheck(s->damage > 0 && s->damage <= 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-fragment_damage %g: expected 0 < d <= 1",
             s->damage);
  PetscCheck(s->velocity_tol >= 0 && std::isfinite(s->velocity_tol), PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-fragment_velocity_tol %g: expected >= 0 m/s", s->velocity_tol);
  (void)c;
  PetscFunctionReturn(0);
}

namespace
{
int Find(std::vector<int> &parent, int a)
{
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

void Unite(std::vector<int> &parent, std::vector<int> &size, int a, int b)
{
  a = Find(parent, a), b = Find(parent, b);
  if (a == b) return;
  if (size[a] < size[b] || (size[a] == size[b] && b < a)) std::swap(a, b);
  parent[b] = a;
  size[a] += size[b];
}

struct Comp {
  long long count = 0;
  int first = 0; // smallest particle index (tie-break)
  double m = 0, mx[3] = {0, 0, 0}, mv[3] = {0, 0, 0};
};
} // namespace

void FindFragments(int n, const double *x, const double *v, const double *mass, const double *failed, const double *damage, double radius,
                   double damage_max, double velocity_tol, FragmentResult *out)
{
  out->label.assign(n, -1);
  out->fragments.clear();
  out->main_count = 0, out->main_mass = 0, out->components = 0;
  for (int d = 0; d < 3; ++d) out->main_v[d] = 0;
  if (n <= 0) return;
  auto finite3 = [&](int p) { return std::isfinite(x[3 * p]) && std::isfinite(x[3 * p + 1]) && std::isfinite(x[3 * p + 2]); };
  std::vector<char> intact(n);
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (int p = 0; p < n; ++p) {
    intact[p] = failed[p] == 0.0 && damage[p] < damage_max && finite3(p);
    if (finite3(p))
      for (int d = 0; d < 3; ++d) lo[d] = std::fmin(lo[d], x[3 * p + d]), hi[d] = std::fmax(hi[d], x[3 * p + d]);
  }
  // Cell grid of size `radius` over the intact particles: sorted (key, index).
  const long long NB = 1ll << 20; // cells per direction at most (clamped)
  auto cell = [&](int p, int d) {
    const double c = std::floor((x[3 * p + d] - lo[d]) / radius);
    return (long long)std::min<double>(std::max(c, 0.0), (double)(NB - 3)) + 1;
  };
  auto key = [&](long long i, long long j, long long k) { return i + NB * (j + NB * k); };
  std::vector<std::pair<long long, int>> cells;
  cells.reserve(n);
  for (int p = 0; p < n; ++p)
    if (intact[p]) cells.push_back({key(cell(p, 0), cell(p, 1), cell(p, 2)), p});
  std::sort(cells.begin(), cells.end());
  std::vector<int> parent(n), size(n, 1);
  std::iota(parent.begin(), parent.end(), 0);
  const double r2 = radius * radius;
  for (const auto &cp : cells) {
    const int p = cp.second;
    const long long ci = cell(p, 0), cj = cell(p, 1), ck = cell(p, 2);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const long long kk = key(ci + di, cj + dj, ck + dk);
          auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(kk, -1));
          for (; it != cells.end() && it->first == kk; ++it) {
            const int q = it->second;
            if (q <= p) continue;
            const double dx = x[3 * p] - x[3 * q], dy = x[3 * p + 1] - x[3 * q + 1], dz = x[3 * p + 2] - x[3 * q + 2];
            if (dx * dx + dy * dy + dz * dz < r2) Unite(parent, size, p, q);
          }
        }
  }
  // Components.
  std::vector<int> comp_of(n, -1), root_comp(n, -1);
  std::vector<Comp> comps;
  for (int p = 0; p < n; ++p) {
    const int r = Find(parent, p);
    if (root_comp[r] < 0) {
      root_comp[r] = (int)comps.size();
      comps.emplace_back();
      comps.back().first = p;
    }
    Comp &c = comps[root_comp[r]];
    comp_of[p] = root_comp[r];
    c.count++;
    c.m += mass[p];
    for (int d = 0; d < 3; ++d) {
      const double xd = std::isfinite(x[3 * p + d]) ? x[3 * p + d] : 0.0;
      c.mx[d] += mass[p] * xd;
      c.mv[d] += mass[p] * v[3 * p + d];
    }
  }
  out->components = (int)comps.size();
  int main = 0;
  for (int k = 1; k < (int)comps.size(); ++k)
    if (comps[k].m > comps[main].m) main = k; // ties: the first (smallest particle index)
  const Comp &M = comps[main];
  double vm[3], cm[3];
  for (int d = 0; d < 3; ++d) vm[d] = M.m > 0 ? M.mv[d] / M.m : 0.0, cm[d] = M.m > 0 ? M.mx[d] / M.m : 0.0;
  out->main_count = M.count, out->main_mass = M.m;
  for (int d = 0; d < 3; ++d) out->main_v[d] = vm[d];
  // Slices of x (width radius): centroid (y, z) of the main body's particles.
  const int nbin = std::isfinite(hi[0] - lo[0]) ? (int)std::min<double>(std::floor((hi[0] - lo[0]) / radius) + 1, 1e7) : 1;
  std::vector<double> bm(nbin, 0.0), by(nbin, 0.0), bz(nbin, 0.0);
  auto bin = [&](int p) { return std::min(nbin - 1, std::max(0, (int)std::floor((x[3 * p] - lo[0]) / radius))); };
  for (int p = 0; p < n; ++p)
    if (comp_of[p] == main && finite3(p)) {
      const int b = bin(p);
      bm[b] += mass[p], by[b] += mass[p] * x[3 * p + 1], bz[b] += mass[p] * x[3 * p + 2];
    }
  std::vector<int> frag_comps;
  for (int k = 0; k < (int)comps.size(); ++k) {
    if (k == main) continue;
    const Comp &c = comps[k];
    if (!(c.m > 0)) continue;
    double rel[3], r = 0;
    for (int d = 0; d < 3; ++d) rel[d] = c.mv[d] / c.m - vm[d], r += rel[d] * rel[d];
    if (!(std::sqrt(r) > velocity_tol)) continue;
    if (c.count == 1) {
      const int p = c.first;
      if (!finite3(p)) continue;
      double dir[3];
      const int b = bin(p);
      if (bm[b] > 0) dir[0] = 0.0, dir[1] = x[3 * p + 1] - by[b] / bm[b], dir[2] = x[3 * p + 2] - bz[b] / bm[b];
      else
        for (int d = 0; d < 3; ++d) dir[d] = x[3 * p + d] - cm[d];
      if (!(rel[0] * dir[0] + rel[1] * dir[1] + rel[2] * dir[2] > 0.0)) continue; // not moving away
    }
    frag_comps.push_back(k);
  }
  std::sort(frag_comps.begin(), frag_comps.end(), [&](int a, int b) {
    if (comps[a].m != comps[b].m) return comps[a].m > comps[b].m;
    return comps[a].first < comps[b].first;
  });
  std::vector<int> id_of(comps.size(), -1);
  for (size_t f = 0; f < frag_comps.size(); ++f) {
    const Comp &c = comps[frag_comps[f]];
    FragmentInfo fi;
    fi.id = (int)f + 1;
    fi.count = c.count;
    fi.mass = c.m;
    double s2 = 0, r2s = 0;
    for (int d = 0; d < 3; ++d) {
      fi.c[d] = c.mx[d] / c.m, fi.v[d] = c.mv[d] / c.m;
      s2 += fi.v[d] * fi.v[d], r2s += (fi.v[d] - vm[d]) * (fi.v[d] - vm[d]);
    }
    fi.speed = std::sqrt(s2), fi.rel_speed = std::sqrt(r2s);
    out->fragments.push_back(fi);
    id_of[frag_comps[f]] = fi.id;
  }
  for (int p = 0; p < n; ++p) out->label[p] = id_of[comp_of[p]];
}

std::vector<std::string> FragmentColumns()
{
  return {"time_s", "fragment", "count", "mass_kg", "cx_m", "cy_m", "cz_m", "speed_mps", "rel_speed_mps"};
}

PetscErrorCode FragmentRecorderSetup(Solver *s)
{
  FragmentRecorder &r = s->fragments;
  PetscFunctionBeginUser;
  PetscCall(FragmentSettingsFromOptions(&s->model->opt, s->sph.fail_damage, &r.set));
  r.next_index = 0;
  r.ran_t.clear(), r.ran_n.clear(), r.label.clear();
  r.label_t = -1;
  PetscFunctionReturn(0);
}

bool FragmentRecorderDue(const Solver *s)
{
  const FragmentRecorder &r = s->fragments;
  return r.next_index < r.set.times.size() && s->t >= r.set.times[r.next_index] * (1 - 1e-9);
}

PetscErrorCode FragmentRecorderRun(Solver *s)
{
  FragmentRecorder &r = s->fragments;
  const ParComm &mpi = s->mpi;
  const int NF = 10; // id, x[3], v[3], mass, failed, damage
  PetscFunctionBeginUser;
  std::vector<double> mine((size_t)NF * s->np);
  for (int p = 0; p < s->np; ++p) {
    double *a = &mine[(size_t)NF * p];
    a[0] = s->id[p];
    for (int d = 0; d < 3; ++d) a[1 + d] = s->x[3 * (size_t)p + d], a[4 + d] = s->v[3 * (size_t)p + d];
    a[7] = s->mass[p], a[8] = s->failed[p], a[9] = s->damage[p];
  }
  std::vector<int> counts(mpi.size, 0), displs(mpi.size, 0);
  int n = s->np;
  PetscCallMPI(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, PETSC_COMM_WORLD));
  int ntot = 0;
  for (int k = 0; k < mpi.size; ++k) displs[k] = ntot, ntot += counts[k];
  std::vector<int> cN(mpi.size), dN(mpi.size);
  for (int k = 0; k < mpi.size; ++k) cN[k] = NF * counts[k], dN[k] = NF * displs[k];
  std::vector<double> all(mpi.rank == 0 ? (size_t)NF * ntot : 0);
  PetscCallMPI(MPI_Gatherv(mine.data(), NF * n, MPI_DOUBLE, all.data(), cN.data(), dN.data(), MPI_DOUBLE, 0, PETSC_COMM_WORLD));
  std::vector<double> labels_all(mpi.rank == 0 ? ntot : 0, -1.0);
  int nfrag = 0;
  if (mpi.rank == 0) {
    // by id: the result does not depend on the rank count or on migrations
    std::vector<int> order(ntot);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return all[(size_t)NF * a] < all[(size_t)NF * b]; });
    std::vector<double> x(3 * (size_t)ntot), v(3 * (size_t)ntot), m(ntot), f(ntot), dmg(ntot);
    for (int k = 0; k < ntot; ++k) {
      const double *a = &all[(size_t)NF * order[k]];
      for (int d = 0; d < 3; ++d) x[3 * (size_t)k + d] = a[1 + d], v[3 * (size_t)k + d] = a[4 + d];
      m[k] = a[7], f[k] = a[8], dmg[k] = a[9];
    }
    FragmentResult res;
    FindFragments(ntot, x.data(), v.data(), m.data(), f.data(), dmg.data(), 2.0 * s->sph.h, r.set.damage, r.set.velocity_tol, &res);
    for (int k = 0; k < ntot; ++k) labels_all[order[k]] = res.label[k];
    for (const FragmentInfo &fi : res.fragments)
      PetscCall(HistoryWriteRow(&r.out, {s->t, (double)fi.id, (double)fi.count, fi.mass, fi.c[0], fi.c[1], fi.c[2], fi.speed, fi.rel_speed}));
    nfrag = (int)res.fragments.size();
    PetscCall(PetscInfo(nullptr, "fragments at t = %g s: %d components, main body %lld particles, %d fragments\n", s->t, res.components,
                        res.main_count, nfrag));
  }
  PetscCallMPI(MPI_Bcast(&nfrag, 1, MPI_INT, 0, PETSC_COMM_WORLD));
  r.label.assign(s->np, -1.0);
  PetscCallMPI(MPI_Scatterv(labels_all.data(), counts.data(), displs.data(), MPI_DOUBLE, r.label.data(), n, MPI_DOUBLE, 0, PETSC_COMM_WORLD));
  r.label_t = s->t;
  r.ran_t.push_back(s->t);
  r.ran_n.push_back(nfrag);
  while (r.next_index < r.set.times.size() && s->t >= r.set.times[r.next_index] * (1 - 1e-9)) r.next_index++;
  PetscFunctionReturn(0);
}

void FragmentRecorderDescribeJson(const Solver *s, JsonWriter &w)
{
  const FragmentRecorder &r = s->fragments;
  w.BeginObject("fragments");
  w.String("file", "fragments.csv");
  w.Number("damage", r.set.damage).Number("velocity_tol_mps", r.set.velocity_tol).Number("radius_m", 2.0 * s->sph.h);
  w.Numbers("times_s", r.ran_t.data(), (int)r.ran_t.size());
  w.Numbers("counts", r.ran_n.data(), (int)r.ran_n.size());
  w.EndObject();
}
