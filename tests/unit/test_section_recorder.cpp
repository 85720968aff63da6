// Section recorder against statics (issue 8 item 1), read back from
// DIR/sections.h5:
//   a simply supported RC beam (elastic concrete, the bar cage bonded, 25 mm
//   particles, 0.5 m span, no friction, no hold-downs, no gravity) under a
//   point load P at midspan (on the top particles of the midspan column)
//   ramped over about three first-mode periods and then held: averaged over
//   the hold, V_z = +P/2 left of the load and -P/2 right of it, M_y = P/2
//   times the distance to the support and P L/4 at midspan, within 5 %, the
//   overhangs within 2 % of P/2 and P L/4 of zero (the default force form;
//   the stress form, biased at this resolution, within 20 %);
//   the same beam flying free at a uniform velocity carries V = M = 0 to
//   round-off (against the resultants of a 1e-6 strain of the section), in
//   both forms, and absorbs no stress work.
#include <catch2/catch.hpp>

#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "model/model.hpp"
#include "solver/solver.hpp"

namespace
{
struct Sections {
  std::vector<double> t, x, V, M;
  std::string sign;
  double z_c = 0, width = 0, x_L = 0, x_R = 0, x_i = 0;
  int complete = -1;
};

std::vector<double> ReadDataset(hid_t f, const char *name)
{
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t sp = H5Dget_space(d);
  hsize_t dims[2] = {1, 1};
  const int rank = H5Sget_simple_extent_dims(sp, dims, nullptr);
  REQUIRE((rank == 1 || rank == 2));
  std::vector<double> a((size_t)dims[0] * (rank == 2 ? dims[1] : 1));
  if (!a.empty()) REQUIRE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.data()) >= 0);
  H5Sclose(sp);
  H5Dclose(d);
  return a;
}

double AttrDouble(hid_t f, const char *name)
{
  double v = NAN;
  const hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  REQUIRE(a >= 0);
  REQUIRE(H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0);
  H5Aclose(a);
  return v;
}

Sections ReadSections(const std::string &path)
{
  Sections s;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  s.t = ReadDataset(f, "time");
  s.x = ReadDataset(f, "x");
  s.V = ReadDataset(f, "V_z");
  s.M = ReadDataset(f, "M_y");
  s.z_c = AttrDouble(f, "z_centroid");
  s.width = AttrDouble(f, "section_width");
  s.x_L = AttrDouble(f, "x_support_left");
  s.x_R = AttrDouble(f, "x_support_right");
  s.x_i = AttrDouble(f, "x_impact");
  {
    const hid_t a = H5Aopen(f, "complete", H5P_DEFAULT);
    REQUIRE(a >= 0);
    REQUIRE(H5Aread(a, H5T_NATIVE_INT, &s.complete) >= 0);
    H5Aclose(a);
  }
  {
    const hid_t a = H5Aopen(f, "sign_convention", H5P_DEFAULT);
    REQUIRE(a >= 0);
    const hid_t t = H5Aget_type(a);
    std::vector<char> buf(H5Tget_size(t) + 1, 0);
    REQUIRE(H5Aread(a, t, buf.data()) >= 0);
    s.sign = buf.data();
    H5Tclose(t);
    H5Aclose(a);
  }
  H5Fclose(f);
  REQUIRE(s.V.size() == s.t.size() * s.x.size());
  REQUIRE(s.M.size() == s.V.size());
  return s;
}

std::string TempDir()
{
  char tmpl[] = "/tmp/rc_sections_XXXXXX";
  const char *d = mkdtemp(tmpl);
  REQUIRE(d != nullptr);
  return d;
}

// The coarse beam of the case tests on a 0.5 m span, quasi-static set-up.
// A particle column stands on each support axis and at midspan (overhangs
// of 112.5 mm, 25 mm lattice cells from the beam end): the reactions and the
// load act at those points (a 20 mm support face between two columns would
// leave a 0.25 mm gap to their contact spheres, and a wider face lets the
// reaction wander across it as the beam rotates).
void BeamOptions(const std::string &dir, double final_time, const char *method)
{
  REQUIRE(PetscOptionsClear(nullptr) == 0);
  REQUIRE(PetscOptionsInsertString(nullptr, "-options_file tests/case/coarse_elastic.opts") == 0);
  const char *kv[][2] = {{"-beam_length", "0.725"},    {"-support_span", "0.5"},       {"-impact_velocity", "0"},
                         {"-gravity", "0"},            {"-hold_down", "false"},        {"-contact_friction", "0"},
                         {"-energy_error_max", "1e9"}, {"-history_interval", "1e-4"}, {"-section_interval", "2e-5"},
                         {"-field_interval", "0"},     {"-section_method", method}};
  for (auto &p : kv) REQUIRE(PetscOptionsSetValue(nullptr, p[0], p[1]) == 0);
  REQUIRE(PetscOptionsSetValue(nullptr, "-final_time", std::to_string(final_time).c_str()) == 0);
  REQUIRE(PetscOptionsSetValue(nullptr, "-output_dir", dir.c_str()) == 0);
}

struct PointLoad {
  std::vector<int> particles;
  double P = 0, T_ramp = 0;
};

// Smooth ramp 0 -> P over T_ramp (half cosine: no jerk at either end), then held.
PetscErrorCode ApplyPointLoad(Solver *s, void *ctx)
{
  const PointLoad *L = static_cast<const PointLoad *>(ctx);
  const double r = s->t < L->T_ramp ? 0.5 * (1.0 - std::cos(M_PI * s->t / L->T_ramp)) : 1.0;
  const double f = r * L->P / L->particles.size();
  for (int p : L->particles) s->fext[3 * (size_t)p + 2] -= f;
  return 0;
}

const double LOAD = 10e3; // N

// Runs the static case; returns sections.h5 and the hold averages of V and M per section.
// T_end: 7 ms averages over nearly two periods of the residual oscillation.
void StaticBeam(const char *method, double T_end, Sections *S, std::vector<double> *V, std::vector<double> *Mo, double *x_mid)
{
  const std::string dir = TempDir();
  // First mode of the 0.5 m span (0.15 m deep, E 30.3 GPa): about 1 kHz by
  // Euler-Bernoulli, lower with shear (a 1.4 ms period measured): ramp over
  // 4 ms, hold, average from 4.5 ms on.
  const double T_ramp = 4e-3;
  BeamOptions(dir, T_end, method);
  Model m;
  REQUIRE(CaseOptionsFromOptions(&m.opt) == 0);
  REQUIRE(ModelBuild(&m) == 0);
  PointLoad load;
  load.P = LOAD, load.T_ramp = T_ramp;
  {
    Solver s;
    REQUIRE(SolverCreate(&m, &s) == 0);
    const double dx = m.lattice.spacing[0], dz = m.lattice.spacing[2];
    for (int p = 0; p < s.np; ++p)
      if (std::fabs(s.x0[3 * p] - m.opt.x_mid) < 0.5 * dx && s.x0[3 * p + 2] > m.opt.beam_height - dz) load.particles.push_back(p);
    REQUIRE(load.particles.size() == 4); // the midspan column, 4 across the width
    s.external_load = ApplyPointLoad;
    s.external_load_ctx = &load;
    REQUIRE(SolverRun(&s) == 0);
    REQUIRE(SolverDestroy(&s) == 0);
  }
  *S = ReadSections(dir + "/sections.h5");
  *x_mid = m.opt.x_mid;
  const size_t ns = S->x.size();
  V->assign(ns, 0.0), Mo->assign(ns, 0.0);
  int rows = 0;
  for (size_t r = 0; r < S->t.size(); ++r)
    if (S->t[r] >= T_ramp + 0.5e-3) {
      for (size_t k = 0; k < ns; ++k) (*V)[k] += S->V[r * ns + k], (*Mo)[k] += S->M[r * ns + k];
      ++rows;
    }
  REQUIRE(rows >= 25);
  for (size_t k = 0; k < ns; ++k) (*V)[k] /= rows, (*Mo)[k] /= rows;
  REQUIRE(ModelDestroy(&m) == 0);
  REQUIRE(PetscOptionsClear(nullptr) == 0);
}

// Worst relative errors against statics: V and M at the sections between the
// support slabs and the load, M at midspan, and the overhangs (clear of the
// support slabs) against P/2 and P L/4.
struct Errors {
  double V = 0, M = 0, M_mid = 0, over = 0;
  int checked = 0;
};

Errors Compare(const char *method, const Sections &S, const std::vector<double> &V, const std::vector<double> &Mo, double x_mid)
{
  const double half = 0.5 * LOAD, Mmax = 0.25 * LOAD * (S.x_R - S.x_L);
  Errors e;
  for (size_t k = 0; k < S.x.size(); ++k) {
    const double x = S.x[k];
    const bool span = x > S.x_L && x < S.x_R;
    const double Vs = !span ? 0.0 : (x < x_mid - 1e-9 ? half : (x > x_mid + 1e-9 ? -half : 0.0));
    const double Ms = !span ? 0.0 : half * std::fmin(x - S.x_L, S.x_R - x);
    std::printf("  %s: x = %.4f m: V = %9.1f N (statics %8.1f), M = %8.1f N m (statics %8.1f)\n", method, x, V[k], Vs, Mo[k], Ms);
    if (x < S.x_L - S.width || x > S.x_R + S.width) {
      e.over = std::fmax(e.over, std::fmax(std::fabs(V[k]) / half, std::fabs(Mo[k]) / Mmax));
    } else if (std::fabs(x - x_mid) < 1e-9) {
      e.M_mid = std::fabs(Mo[k] / Ms - 1);
    } else if (span && std::fabs(x - S.x_L) > S.width && std::fabs(x - S.x_R) > S.width) {
      e.V = std::fmax(e.V, std::fabs(V[k] / Vs - 1));
      e.M = std::fmax(e.M, std::fabs(Mo[k] / Ms - 1));
      ++e.checked;
    }
  }
  std::printf("  %s: worst |V/statics - 1| %.4f, |M/statics - 1| %.4f, midspan M %.4f, overhangs %.4f\n", method, e.V, e.M, e.M_mid, e.over);
  return e;
}
} // namespace

TEST_CASE("Section recorder: a statically loaded simply supported beam carries V = P/2 and M = P a/2", "[sections]")
{
  Sections S;
  std::vector<double> V, M;
  double x_mid;
  StaticBeam("force", 7e-3, &S, &V, &M, &x_mid);
  CHECK(S.complete == 1);
  CHECK(S.sign.find("+P/2 left of the load") != std::string::npos);
  CHECK(S.z_c == Approx(0.075));
  CHECK(S.width == Approx(0.05));
  CHECK(S.x_i == Approx(x_mid));
  // sections every 50 mm from midspan (0.3625 m) inside the 0.725 m beam, 0.0125 .. 0.7125: the supports among them
  REQUIRE(S.x.size() == 15);
  CHECK(S.x[0] == Approx(0.0125));
  CHECK(S.x[2] == Approx(S.x_L));
  CHECK(S.x[7] == Approx(x_mid));
  CHECK(S.x[12] == Approx(S.x_R));
  const Errors f = Compare("force", S, V, M, x_mid);
  CHECK(f.checked == 8);
  CHECK(f.V < 0.05);
  CHECK(f.M < 0.05);
  CHECK(f.M_mid < 0.05);
  CHECK(f.over < 0.02);
  // The stress form (particle stresses; its bias at 25 mm: section_recorder.hpp),
  // averaged over 0.5 ms only (the residual oscillation is a few % of P/2).
  StaticBeam("stress", 5e-3, &S, &V, &M, &x_mid);
  const Errors st = Compare("stress", S, V, M, x_mid);
  CHECK(st.checked == 8);
  CHECK(st.V < 0.2);
  CHECK(st.M < 0.2);
}

TEST_CASE("Section recorder: a beam flying free at a uniform velocity carries no shear and no moment", "[sections]")
{
  for (const char *method : {"force", "stress"}) {
    const std::string dir = TempDir();
    BeamOptions(dir, 1e-3, method);
    // away from the supports and the impactor (lifted well clear)
    REQUIRE(PetscOptionsSetValue(nullptr, "-impactor_gap", "0.05") == 0);
    Model m;
    REQUIRE(CaseOptionsFromOptions(&m.opt) == 0);
    REQUIRE(ModelBuild(&m) == 0);
    {
      Solver s;
      REQUIRE(SolverCreate(&m, &s) == 0);
      const double v[3] = {0.7, -0.4, 1.1}; // m/s, upward: off the supports
      for (int p = 0; p < s.np; ++p)
        for (int d = 0; d < 3; ++d) s.v[3 * p + d] = v[d];
      BodyState &cage = s.bodies[m.cage];
      for (int n = 0; n < cage.fb.nn; ++n)
        for (int d = 0; d < 3; ++d) cage.v[3 * n + d] = v[d];
      REQUIRE(SolverRun(&s) == 0);
      CHECK(s.regions.E[0] + s.regions.E[1] < 1e-12); // no stress work either (J)
      REQUIRE(SolverDestroy(&s) == 0);
    }
    const Sections S = ReadSections(dir + "/sections.h5");
    REQUIRE(S.t.size() > 40);
    double vmax = 0, mmax = 0;
    for (double a : S.V) vmax = std::fmax(vmax, std::fabs(a));
    for (double a : S.M) mmax = std::fmax(mmax, std::fabs(a));
    // scales: the resultants of a strain of 1e-6 of the gross section (E A eps, E I kappa with kappa = eps / (h/2))
    const double E = 30.3e9, b = 0.1, h = 0.15, N1 = E * b * h * 1e-6, M1 = E * b * h * h * h / 12 * 1e-6 / (0.5 * h);
    std::printf("  free flight (%s): max |V| = %.3e N (scale %.3g N), max |M| = %.3e N m (scale %.3g N m)\n", method, vmax, N1, mmax, M1);
    CHECK(vmax < 1e-6 * N1);
    CHECK(mmax < 1e-6 * M1);
    REQUIRE(ModelDestroy(&m) == 0);
    REQUIRE(PetscOptionsClear(nullptr) == 0);
  }
}
