// Hex8 element kernels: the uniform-strain gradient against Gauss
// quadrature, the patch test on a distorted mesh (elastic and J2), a finite
// rigid rotation, hourglass resistance, the stable step and inversion detection.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "fem/fem_host.hpp"
#include "fem/hex8_kern.hpp"
#include "fem/hex8_surface.hpp"

namespace {

// Owns the arrays a FemBody points into.
struct TestBody {
  std::vector<int> conn, fixed;
  std::vector<double> X0, x, v, f, mass, stress, eps_p, hg, vol0;
  FemBody body;
  void Bind(const FemMaterial &mat)
  {
    const int nn = (int)X0.size() / 3, ne = (int)conn.size() / 8;
    x = X0;
    v.assign(3 * nn, 0.0), f.assign(3 * nn, 0.0), mass.assign(nn, 0.0), fixed.assign(nn, 0);
    stress.assign(6 * ne, 0.0), eps_p.assign(ne, 0.0), hg.assign(12 * ne, 0.0), vol0.assign(ne, 0.0);
    body = FemBody{nn,          ne,           conn.data(),   X0.data(),    x.data(),  v.data(),    f.data(),
                   mass.data(), fixed.data(), stress.data(), eps_p.data(), hg.data(), vol0.data(), mat};
    Hex8CellVolumes(ne, conn.data(), X0.data(), vol0.data(), nullptr);
    Hex8LumpedMass(nn, ne, conn.data(), X0.data(), FemMaterialElastic(mat).rho, mass.data());
  }
};

// Structured nx x ny x nz block of size lx x ly x lz.
void BlockMesh(int nx, int ny, int nz, double lx, double ly, double lz, TestBody &tb)
{
  auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  tb.X0.clear(), tb.conn.clear();
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) tb.X0.insert(tb.X0.end(), {lx * i / nx, ly * j / ny, lz * k / nz});
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        tb.conn.insert(tb.conn.end(), {id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                                       id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
}

// Deterministic pseudo-random numbers in [-1, 1].
double Rand(unsigned &s)
{
  s = s * 1664525u + 1013904223u;
  return (s >> 8) * (2.0 / 16777216.0) - 1.0;
}

FemMaterial SteelElastic(double hg_coef)
{
  FemMaterial m{};
  m.id = FEM_MATERIAL_ELASTIC;
  m.elastic = {188e9, 0.30, 7800.0};
  m.hg_coef = hg_coef;
  return m;
}

FemMaterial SteelJ2Mat(double hg_coef)
{
  FemMaterial m = SteelElastic(hg_coef);
  m.id = FEM_MATERIAL_J2;
  m.j2.elastic = m.elastic;
  m.j2.fy = 345e6, m.j2.Et = 1.88e9, m.j2.cs_C = 0.0, m.j2.cs_P = 5.0;
  return m;
}

double Sym6Norm(const double s[6]) { return std::sqrt(Sym6Ddot(s, s)); }

// Element e's node coordinates from a nodal array.
void Gather(const TestBody &tb, const std::vector<double> &X, int e, double xe[24])
{
  for (int I = 0; I < 8; ++I)
    for (int d = 0; d < 3; ++d) xe[3 * I + d] = X[3 * tb.conn[8 * e + I] + d];
}

} // namespace

TEST_CASE("Hex8 uniform-strain gradient equals the Gauss-integrated mean gradient", "[hex8]")
{
  unsigned seed = 7;
  for (int trial = 0; trial < 20; ++trial) {
    double xe[24];
    for (int I = 0; I < 8; ++I)
      for (int d = 0; d < 3; ++d) xe[3 * I + d] = 0.5 * (Hex8NodeSign(I, d) + 1.0) + 0.2 * Rand(seed) + 3.0;
    double b[24], xl[24];
    Hex8Localize(xe, xl);
    Hex8Gradient(xl, b);
    const double V = Hex8VolumeFromGradient(xl, b);
    // Reference: integral of dN_I/dx over the element by 2x2x2 Gauss (exact:
    // det(J) J^-T dN/dxi is the cofactor matrix times dN/dxi, a polynomial of
    // degree <= 3 in each reference coordinate).
    const double g = 1.0 / std::sqrt(3.0);
    double bref[24] = {0}, Vref = 0.0;
    for (int q = 0; q < 8; ++q) {
      const double r = g * Hex8NodeSign(q, 0), s = g * Hex8NodeSign(q, 1), t = g * Hex8NodeSign(q, 2);
      double J[9], Ji[9];
      Hex8Jacobian(xe, r, s, t, J);
      const double det = Mat3Inverse(J, Ji);
      Vref += det;
      for (int I = 0; I < 8; ++I) {
        const double a = Hex8NodeSign(I, 0), c = Hex8NodeSign(I, 1), e = Hex8NodeSign(I, 2);
        const double dN[3] = {0.125 * a * (1 + c * s) * (1 + e * t), 0.125 * c * (1 + a * r) * (1 + e * t),
                              0.125 * e * (1 + a * r) * (1 + c * s)};
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) bref[3 * I + i] += det * Ji[3 * k + i] * dN[k]; // dN/dx_i = sum_k dN/dxi_k dxi_k/dx_i
      }
    }
    REQUIRE(V == Approx(Vref).epsilon(1e-13));
    for (int k = 0; k < 24; ++k) REQUIRE(b[k] == Approx(bref[k]).margin(1e-14));
    // Consistency: sum_I b_iI = 0 and sum_I x_jI b_iI = V delta_ij.
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double s0 = 0.0, s1 = 0.0;
        for (int I = 0; I < 8; ++I) s0 += b[3 * I + i], s1 += xl[3 * I + j] * b[3 * I + i];
        REQUIRE(s0 == Approx(0.0).margin(1e-15));
        REQUIRE(s1 == Approx(i == j ? V : 0.0).margin(1e-15));
      }
  }
}

// Reference for the patch test: the same hypoelastic/J2 update driven by the
// analytic velocity gradient of the prescribed field.
static void PatchTest(const FemMaterial &mat, double rate_scale, int nsteps, double dt)
{
  TestBody tb;
  BlockMesh(2, 2, 2, 1.0, 1.0, 1.0, tb);
  unsigned seed = 11;
  for (double &c : tb.X0) c += 0.08 * Rand(seed); // distort every node, the centre one too
  tb.Bind(mat);
  REQUIRE(Hex8CellVolumes(tb.body.ne, tb.body.conn, tb.body.X0, nullptr, nullptr) == 0);
  const int centre = 13; // node (1,1,1): interior, shared by all 8 cells
  // Linear velocity field v = L0 X (a linear displacement field u = t L0 X).
  const double L0[9] = {1.0, 0.3, -0.2, 0.1, -0.4, 0.25, -0.15, 0.2, 0.6};
  double L0s[9];
  for (int k = 0; k < 9; ++k) L0s[k] = rate_scale * L0[k];
  const int nn = tb.body.nn;
  for (int n = 0; n < nn; ++n)
    for (int i = 0; i < 3; ++i)
      tb.v[3 * n + i] = L0s[3 * i] * tb.X0[3 * n] + L0s[3 * i + 1] * tb.X0[3 * n + 1] + L0s[3 * i + 2] * tb.X0[3 * n + 2];
  double s_ref[6] = {0, 0, 0, 0, 0, 0}, ep_ref = 0.0;
  for (int step = 0; step < nsteps; ++step) {
    for (int k = 0; k < 3 * nn; ++k) tb.x[k] += dt * tb.v[k];
    std::fill(tb.f.begin(), tb.f.end(), 0.0);
    double pint, phg;
    int bad;
    REQUIRE(FemInternalForce(tb.body, dt, &pint, &phg, &bad) == RC_STATUS_OK);
    REQUIRE(bad == -1);
    // Mid-step geometry x = (I + t L0) X, so L = L0 (I + t L0)^-1.
    const double t = (step + 0.5) * dt;
    double F[9], Fi[9], L[9], D[6], W[3], deps[6];
    for (int k = 0; k < 9; ++k) F[k] = (k % 4 == 0 ? 1.0 : 0.0) + t * L0s[k];
    Mat3Inverse(F, Fi);
    Mat3Mul(L0s, Fi, L);
    Mat3SymSkew(L, D, W);
    for (int k = 0; k < 6; ++k) deps[k] = D[k] * dt;
    Sym6JaumannRotate(s_ref, W, dt);
    if (mat.id == FEM_MATERIAL_J2)
      J2Update(mat.j2, deps, dt, s_ref, &ep_ref, nullptr);
    else
      ElasticUpdate(mat.elastic, deps, s_ref);
    REQUIRE(phg == Approx(0.0).margin(1e-12 * std::fabs(pint)));
  }
  const double sn = Sym6Norm(s_ref);
  REQUIRE(sn > 1e6);
  for (int e = 0; e < tb.body.ne; ++e) {
    for (int k = 0; k < 6; ++k) REQUIRE(std::fabs(tb.stress[6 * e + k] - s_ref[k]) <= 1e-10 * sn);
    if (mat.id == FEM_MATERIAL_J2) REQUIRE(tb.eps_p[e] == Approx(ep_ref).epsilon(1e-10));
    for (int k = 0; k < 12; ++k) REQUIRE(std::fabs(tb.hg[12 * e + k]) <= 1e-10 * sn * 0.25);
  }
  // Interior node: forces of the 8 cells cancel. Scale: sigma times a face area (0.5 m)^2.
  for (int i = 0; i < 3; ++i) REQUIRE(std::fabs(tb.f[3 * centre + i]) <= 1e-10 * sn * 0.25);
  // A boundary node does carry force (the check above is not vacuous).
  REQUIRE(std::fabs(tb.f[0]) + std::fabs(tb.f[1]) + std::fabs(tb.f[2]) > 1e-3 * sn * 0.25);
  if (mat.id == FEM_MATERIAL_J2) REQUIRE(ep_ref > 1e-3); // the path went well into plastic flow
}

TEST_CASE("Hex8 patch test: a linear field on a distorted mesh gives the uniform stress exactly", "[hex8]")
{
  SECTION("elastic") { PatchTest(SteelElastic(0.1), 1e-2, 20, 1e-3); }
  SECTION("J2, into plastic flow") { PatchTest(SteelJ2Mat(0.1), 1.0, 100, 1e-4); }
}

TEST_CASE("Hex8 finite rigid rotation: stress turns with the body, no strain", "[hex8]")
{
  // 90 degrees about the axis (1,1,1)/sqrt(3) in N steps, positions
  // prescribed exactly on the rotation, v = chord velocity.
  TestBody tb;
  BlockMesh(2, 1, 1, 0.02, 0.01, 0.01, tb);
  tb.Bind(SteelJ2Mat(0.1));
  const double s0[6] = {300e6, 0, 0, 0, 0, 0}; // uniaxial, 87% of fy: any strain error would yield
  for (int e = 0; e < tb.body.ne; ++e)
    for (int k = 0; k < 6; ++k) tb.stress[6 * e + k] = s0[k];
  const int N = 20000;
  const double dt = 1e-7, theta_end = M_PI / 2;
  const double ax[3] = {1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
  auto Rot = [&](double th, double R[9]) {
    const double c = std::cos(th), s = std::sin(th), C = 1 - c;
    const double x = ax[0], y = ax[1], z = ax[2];
    const double r[9] = {c + x * x * C,     x * y * C - z * s, x * z * C + y * s, y * x * C + z * s, c + y * y * C,
                         y * z * C - x * s, z * x * C - y * s, z * y * C + x * s, c + z * z * C};
    for (int k = 0; k < 9; ++k) R[k] = r[k];
  };
  const int nn = tb.body.nn;
  double pint_sum = 0.0;
  for (int step = 0; step < N; ++step) {
    double R[9];
    Rot(theta_end * (step + 1) / N, R);
    for (int n = 0; n < nn; ++n)
      for (int i = 0; i < 3; ++i) {
        const double xn = R[3 * i] * tb.X0[3 * n] + R[3 * i + 1] * tb.X0[3 * n + 1] + R[3 * i + 2] * tb.X0[3 * n + 2] + 0.1 * i;
        tb.v[3 * n + i] = (xn - tb.x[3 * n + i]) / dt; // the first step also translates by (0, 0.1, 0.2) m
        tb.x[3 * n + i] = xn;
      }
    double pint, phg;
    REQUIRE(FemInternalForce(tb.body, dt, &pint, &phg, nullptr) == RC_STATUS_OK);
    pint_sum += pint * dt;
  }
  double R[9], S0[9], RS[9], RSRt[9], Rt[9];
  Rot(theta_end, R);
  Sym6ToMat3(s0, S0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rt[3 * i + j] = R[3 * j + i];
  Mat3Mul(R, S0, RS);
  Mat3Mul(RS, Rt, RSRt);
  const double expect[6] = {RSRt[0], RSRt[4], RSRt[8], RSRt[1], RSRt[5], RSRt[2]};
  for (int e = 0; e < tb.body.ne; ++e) {
    const double *s = &tb.stress[6 * e];
    double diff[6];
    for (int k = 0; k < 6; ++k) diff[k] = s[k] - expect[k];
    // Forward-Euler Jaumann rotation grows the deviator by ~ (theta dtheta)
    // over the path: 1.2e-4 here; D is zero to round-off (mid-point geometry).
    REQUIRE(Sym6Norm(diff) <= 5e-4 * Sym6Norm(s0));
    REQUIRE(Sym6Trace(s) == Approx(Sym6Trace(s0)).epsilon(1e-10));    // trace: exact
    REQUIRE(std::sqrt(3 * Sym6J2(s)) == Approx(300e6).epsilon(5e-4)); // von Mises stress
    REQUIRE(tb.eps_p[e] == 0.0);
    for (int k = 0; k < 12; ++k) REQUIRE(std::fabs(tb.hg[12 * e + k]) < 1e-6); // N; sigma*area ~ 3e4 N
  }
  REQUIRE(std::fabs(pint_sum) < 1e-9 * 300e6 * 2e-6); // no stress work (sigma * volume scale)
}

TEST_CASE("Hex8 hourglass: the mode is resisted with the stated stiffness, a linear field is not", "[hex8]")
{
  const double a = 0.01;
  const FemMaterial mat = SteelElastic(0.1);
  TestBody tb;
  BlockMesh(1, 1, 1, a, a, a, tb);
  tb.Bind(mat);
  const double rho = mat.elastic.rho;
  const double m = rho * a * a * a / 8;
  REQUIRE(tb.mass[0] == Approx(m).epsilon(1e-14));
  // Stiffness per unit-normalised mode for a cube: hg_coef (lambda+2mu) a / 2.
  double b[24], xl[24], xe[24];
  Gather(tb, tb.X0, 0, xe);
  Hex8Localize(xe, xl);
  Hex8Gradient(xl, b);
  const double k = Hex8HourglassStiffness(mat, b, a * a * a);
  REQUIRE(k == Approx(0.1 * FemMaterialPModulus(mat) * a / 2).epsilon(1e-14));
  // Drive the x-velocity in the xi*eta mode: Gamma = +-1 at the nodes; modal
  // equation m d'' = -k d for u = d Gamma, so omega = sqrt(k/m).
  const double v0 = 1e-3;
  for (int I = 0; I < 8; ++I) tb.v[3 * tb.conn[I]] = v0 * Hex8NodeSign(I, 0) * Hex8NodeSign(I, 1);
  const double omega = std::sqrt(k / m), T = 2 * M_PI / omega;
  const double dt = 0.01 * FemStableDt(tb.body, nullptr);
  const double ke0 = 0.5 * 8 * m * v0 * v0;
  double e_hg = 0.0, e_hg_max = 0.0, t = 0.0, t_cross[3];
  int ncross = 0;
  double prev_d = 0.0;
  for (int step = 0; ncross < 3 && step < 200000; ++step) {
    for (int kx = 0; kx < 24; ++kx) tb.x[kx] += dt * tb.v[kx];
    std::fill(tb.f.begin(), tb.f.end(), 0.0);
    double pint, phg;
    REQUIRE(FemInternalForce(tb.body, dt, &pint, &phg, nullptr) == RC_STATUS_OK);
    e_hg += phg * dt;
    e_hg_max = std::max(e_hg_max, e_hg);
    t += dt;
    const int n2 = tb.conn[2]; // local node 2 has Gamma = +1
    const double d = tb.x[3 * n2] - tb.X0[3 * n2];
    if (step > 0 && prev_d * d < 0) t_cross[ncross++] = t - dt * d / (d - prev_d);
    prev_d = d;
    for (int kx = 0; kx < 24; ++kx) tb.v[kx] += dt * tb.f[kx] / m;
    // The mode strains nothing at the centre: no stress to first order in
    // the amplitude (the scale of a real strain of that size is E d/a).
    REQUIRE(Sym6Norm(&tb.stress[0]) < 1e-6 * mat.elastic.E * (v0 / omega) / a);
  }
  REQUIRE(ncross == 3);
  // Zero crossings at T/2, T, 3T/2 (d starts at 0 going up).
  REQUIRE(t_cross[2] - t_cross[0] == Approx(T).epsilon(1e-4)); // leapfrog error (omega dt)^2/24 ~ 2e-6
  REQUIRE(e_hg_max == Approx(ke0).epsilon(1e-4));              // all the kinetic energy is stored at the turning points
  double ke = 0.0;
  for (int kx = 0; kx < 24; ++kx) ke += 0.5 * m * tb.v[kx] * tb.v[kx];
  REQUIRE(ke + e_hg == Approx(ke0).epsilon(1e-4));

  SECTION("without hourglass stiffness the mode is free (zero energy)")
  {
    TestBody tf;
    BlockMesh(1, 1, 1, a, a, a, tf);
    tf.Bind(SteelElastic(0.0));
    for (int I = 0; I < 8; ++I) tf.v[3 * tf.conn[I]] = v0 * Hex8NodeSign(I, 0) * Hex8NodeSign(I, 1);
    for (int step = 0; step < 1000; ++step) {
      for (int kx = 0; kx < 24; ++kx) tf.x[kx] += dt * tf.v[kx];
      std::fill(tf.f.begin(), tf.f.end(), 0.0);
      double pint, phg;
      FemInternalForce(tf.body, dt, &pint, &phg, nullptr);
      for (int kx = 0; kx < 24; ++kx) tf.v[kx] += dt * tf.f[kx] / m;
    }
    REQUIRE(tf.v[3 * tf.conn[2]] == Approx(v0).epsilon(1e-6));
  }
  SECTION("a linear velocity field excites no hourglass force")
  {
    TestBody tl;
    BlockMesh(1, 1, 1, a, a, a, tl);
    unsigned seed = 3;
    for (double &c : tl.X0) c += 0.1 * a * Rand(seed);
    tl.Bind(mat);
    const double L0[9] = {1, 2, 3, -1, 0.5, 0.2, 0.3, -0.7, 0.1};
    for (int I = 0; I < 8; ++I)
      for (int i = 0; i < 3; ++i)
        tl.v[3 * I + i] = L0[3 * i] * tl.X0[3 * I] + L0[3 * i + 1] * tl.X0[3 * I + 1] + L0[3 * i + 2] * tl.X0[3 * I + 2];
    for (int step = 0; step < 100; ++step) {
      for (int kx = 0; kx < 24; ++kx) tl.x[kx] += dt * tl.v[kx];
      double pint, phg;
      FemInternalForce(tl.body, dt, &pint, &phg, nullptr);
      REQUIRE(std::fabs(phg) <= 1e-12 * std::fabs(pint));
    }
    for (int kx = 0; kx < 12; ++kx) REQUIRE(std::fabs(tl.hg[kx]) <= 1e-12 * k * a);
  }
}

TEST_CASE("Hex8 stable dt: closed form for a brick, sharp for a free cube", "[hex8]")
{
  const double E = 188e9, nu = 0.3, rho = 7800;
  const double lam = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  SECTION("brick 10 x 5 x 4 mm: dt = smallest edge / sqrt((3 lambda + 2 mu)/rho)")
  {
    TestBody tb;
    BlockMesh(1, 1, 1, 0.010, 0.005, 0.004, tb);
    tb.Bind(SteelJ2Mat(0.0));
    double xe[24];
    Gather(tb, tb.X0, 0, xe);
    REQUIRE(Hex8CharLength(xe) == Approx(0.004).epsilon(1e-13)); // V / A_max
    int crit;
    REQUIRE(FemStableDt(tb.body, &crit) == Approx(0.004 / std::sqrt((3 * lam + 2 * mu) / rho)).epsilon(1e-12));
    REQUIRE(crit == 0);
    tb.body.mat.hg_coef = 0.1; // hourglass stiffness can only lower it
    REQUIRE(FemStableDt(tb.body, nullptr) < 0.004 / std::sqrt((3 * lam + 2 * mu) / rho));
  }
  SECTION("free cube with random velocities: stable at 0.98 dt, diverges at 1.03 dt")
  {
    for (double fac : {0.98, 1.03}) {
      TestBody tb;
      BlockMesh(1, 1, 1, 0.01, 0.01, 0.01, tb);
      tb.Bind(SteelElastic(0.0));
      unsigned seed = 1;
      for (double &q : tb.v) q = 1e-3 * Rand(seed);
      const double dt = fac * FemStableDt(tb.body, nullptr);
      double vmax = 0.0;
      for (int step = 0; step < 5000; ++step) {
        for (int k = 0; k < 24; ++k) tb.x[k] += dt * tb.v[k];
        std::fill(tb.f.begin(), tb.f.end(), 0.0);
        FemInternalForce(tb.body, dt, nullptr, nullptr, nullptr);
        for (int k = 0; k < 24; ++k) tb.v[k] += dt * tb.f[k] / tb.mass[k / 3], vmax = std::max(vmax, std::fabs(tb.v[k]));
        if (vmax > 1.0) break;
      }
      if (fac < 1.0)
        REQUIRE(vmax < 2e-3); // bounded by the initial |v| <= 1e-3 times a modal factor
      else
        REQUIRE(vmax > 1.0); // grows without bound
    }
  }
}

TEST_CASE("FemInternalForce reports an inverted element by index", "[hex8]")
{
  TestBody tb;
  BlockMesh(3, 1, 1, 0.03, 0.01, 0.01, tb);
  tb.Bind(SteelElastic(0.1));
  // Fold the last cell over: its own nodes (x index 3: 3, 7, 11, 15) move
  // from x = 0.03 to x = 0, left of its other face at x = 0.02.
  for (int n : {3, 7, 11, 15}) tb.x[3 * n] = 0.0;
  double pint, phg;
  int bad = -7;
  const int st = FemInternalForce(tb.body, 0.0, &pint, &phg, &bad);
  REQUIRE((st & RC_STATUS_INVERTED) != 0);
  REQUIRE(bad == 2);
}

// MPI splits a body's elements over the ranks (SolverBodyOwnership): the
// element ranges together must give the whole-body forces, powers and states.
TEST_CASE("Hex8 internal forces over element ranges add up to the whole body", "[hex8]")
{
  TestBody whole, split;
  BlockMesh(4, 2, 3, 0.4, 0.2, 0.3, whole);
  unsigned seed = 5;
  for (double &c : whole.X0) c += 0.01 * Rand(seed);
  split.X0 = whole.X0, split.conn = whole.conn;
  whole.Bind(SteelJ2Mat(0.1)), split.Bind(SteelJ2Mat(0.1));
  const int nn = whole.body.nn, ne = whole.body.ne;
  for (int k = 0; k < 3 * nn; ++k) whole.v[k] = split.v[k] = 40.0 * Rand(seed); // yields within a few steps
  const double dt = 2e-7;
  double p_whole = 0, h_whole = 0, p_split = 0, h_split = 0;
  for (int step = 0; step < 20; ++step) {
    for (int k = 0; k < 3 * nn; ++k) whole.x[k] += dt * whole.v[k], split.x[k] += dt * split.v[k];
    std::fill(whole.f.begin(), whole.f.end(), 0.0), std::fill(split.f.begin(), split.f.end(), 0.0);
    double pi, ph;
    REQUIRE(FemInternalForce(whole.body, dt, &pi, &ph) == RC_STATUS_OK);
    p_whole += pi, h_whole += ph;
    const int cuts[4] = {0, 7, 13, ne}; // three "ranks", uneven shares
    for (int r = 0; r < 3; ++r) {
      REQUIRE(FemInternalForceRange(split.body, cuts[r], cuts[r + 1], dt, &pi, &ph) == RC_STATUS_OK);
      p_split += pi, h_split += ph;
    }
    double fmax = 0;
    for (int k = 0; k < 3 * nn; ++k) fmax = std::max(fmax, std::fabs(whole.f[k]));
    REQUIRE(fmax > 0);
    for (int k = 0; k < 3 * nn; ++k) REQUIRE(std::fabs(whole.f[k] - split.f[k]) <= 1e-12 * fmax);
  }
  REQUIRE(p_split == Approx(p_whole).epsilon(1e-12));
  REQUIRE(h_split == Approx(h_whole).epsilon(1e-12).margin(1e-30));
  double ep_max = 0;
  for (int e = 0; e < ne; ++e) {
    ep_max = std::max(ep_max, whole.eps_p[e]);
    REQUIRE(split.eps_p[e] == whole.eps_p[e]); // each element's update is the same arithmetic
    for (int k = 0; k < 6; ++k) REQUIRE(split.stress[6 * e + k] == whole.stress[6 * e + k]);
  }
  REQUIRE(ep_max > 0); // the J2 return was exercised
}
