// Fragment finder on synthetic swarms (issue 8 item 3): two separated blocks
// moving apart give exactly one fragment with the right count, mass and
// centroid; a piece moving with the body is none; a broken band of particles
// splits a block only when the intact particles on either side of it are
// farther apart than the kernel support 2h; a single
// broken particle counts only when it flies away from the body; the result
// does not depend on the particles' order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "solver/fragments.hpp"

namespace
{
struct Swarm {
  std::vector<double> x, v, m, failed, damage;
  int n() const { return (int)m.size(); }
  // nx x ny x nz block of spacing dx from corner c, velocity u, particle mass mp
  void Block(int nx, int ny, int nz, double dx, const double c[3], const double u[3], double mp)
  {
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          x.insert(x.end(), {c[0] + (i + 0.5) * dx, c[1] + (j + 0.5) * dx, c[2] + (k + 0.5) * dx});
          v.insert(v.end(), {u[0], u[1], u[2]});
          m.push_back(mp), failed.push_back(0.0), damage.push_back(0.0);
        }
  }
  FragmentResult Find(double radius, double tol = 0.5, double dmax = 0.99) const
  {
    FragmentResult r;
    FindFragments(n(), x.data(), v.data(), m.data(), failed.data(), damage.data(), radius, dmax, tol, &r);
    return r;
  }
};

const double DX = 0.01, H = 1.3 * DX, R = 2 * H; // spacing, smoothing length, support radius
} // namespace

TEST_CASE("Two blocks moving apart: exactly one fragment with its mass and centroid", "[fragments]")
{
  Swarm s;
  const double c0[3] = {0, 0, 0}, u0[3] = {0.1, 0, -0.2};
  s.Block(12, 4, 6, DX, c0, u0, 2.0); // the beam: 288 particles, 2 kg each
  // a 3 x 2 x 2 piece 5 spacings beyond the beam's end, flying off at 3 m/s
  const double c1[3] = {0.12 + 5 * DX, 0.01, 0.02}, u1[3] = {3.0, 0.0, 1.0};
  s.Block(3, 2, 2, DX, c1, u1, 1.5);
  const FragmentResult r = s.Find(R);
  CHECK(r.components == 2);
  CHECK(r.main_count == 288);
  CHECK(r.main_mass == Approx(576.0));
  CHECK(r.main_v[0] == Approx(0.1));
  REQUIRE(r.fragments.size() == 1);
  const FragmentInfo &f = r.fragments[0];
  CHECK(f.id == 1);
  CHECK(f.count == 12);
  CHECK(f.mass == Approx(18.0));
  CHECK(f.c[0] == Approx(c1[0] + 1.5 * DX));
  CHECK(f.c[1] == Approx(c1[1] + 1.0 * DX));
  CHECK(f.c[2] == Approx(c1[2] + 1.0 * DX));
  CHECK(f.speed == Approx(std::sqrt(10.0)));
  CHECK(f.rel_speed == Approx(std::sqrt(2.9 * 2.9 + 1.2 * 1.2)));
  for (int p = 0; p < s.n(); ++p) REQUIRE(r.label[p] == (p < 288 ? -1 : 1));

  // Moving with the body to within the tolerance (0.4 m/s apart): no fragment.
  for (int p = 288; p < s.n(); ++p) s.v[3 * p] = 0.5, s.v[3 * p + 1] = 0.0, s.v[3 * p + 2] = -0.2;
  CHECK(s.Find(R).fragments.empty());
  // The same piece touching the body (within 2h) is part of it, whatever its speed.
  for (int p = 288; p < s.n(); ++p) s.x[3 * p] -= 4 * DX, s.v[3 * p] = 5.0;
  const FragmentResult t = s.Find(R);
  CHECK(t.components == 1);
  CHECK(t.fragments.empty());
}

TEST_CASE("A broken band splits a block only when its two sides are farther apart than 2h", "[fragments]")
{
  for (int band : {1, 2, 3}) {
    Swarm s;
    const double c[3] = {0, 0, 0}, u[3] = {0, 0, 0};
    s.Block(20, 3, 3, DX, c, u, 1.0);
    // columns 12 .. 12 + band - 1 broken (damage at the threshold), the part beyond moves at 1 m/s along x
    for (int p = 0; p < s.n(); ++p) {
      const int i = (int)std::floor(s.x[3 * p] / DX);
      if (i >= 12 && i < 12 + band) s.damage[p] = 0.99;
      if (i >= 12 + band) s.v[3 * p] = 1.0;
    }
    const FragmentResult r = s.Find(R);
    INFO("band of " << band << " columns: " << r.components << " components");
    // 2h = 2.6 spacings: the intact columns on either side of a band of b
    // columns are b + 1 spacings apart, connected for b = 1 only
    if (band == 1) {
      CHECK(r.components == 1 + 9 * band); // the body and the broken singletons
      CHECK(r.fragments.empty());          // the singletons do not move
    } else {
      CHECK(r.components == 2 + 9 * band);
      REQUIRE(r.fragments.size() == 1);
      CHECK(r.fragments[0].count == 9 * (20 - 12 - band));
      CHECK(r.fragments[0].rel_speed == Approx(1.0));
    }
  }
  // the failure flag breaks like the damage does
  Swarm s;
  const double c[3] = {0, 0, 0}, u[3] = {0, 0, 0};
  s.Block(20, 3, 3, DX, c, u, 1.0);
  for (int p = 0; p < s.n(); ++p) {
    const int i = (int)std::floor(s.x[3 * p] / DX);
    if (i >= 12 && i < 15) s.failed[p] = 1.0;
    if (i >= 15) s.v[3 * p + 2] = -2.0;
  }
  REQUIRE(s.Find(R).fragments.size() == 1);
  CHECK(s.Find(R).fragments[0].count == 45);
}

TEST_CASE("A single broken particle is a fragment only when it flies away from the body", "[fragments]")
{
  Swarm s;
  const double c[3] = {0, 0, 0}, u[3] = {0, 0, 0};
  s.Block(10, 4, 4, DX, c, u, 1.0);
  const int top = s.n(), bottom = top + 1; // one above the top face (broken, 3 spacings up), one below the bottom
  s.x.insert(s.x.end(), {0.055, 0.02, 0.04 + 3 * DX, 0.025, 0.02, -3 * DX});
  s.v.insert(s.v.end(), {0, 0, 2.0, 0, 0, -2.0}); // both moving away
  s.m.insert(s.m.end(), {1.0, 1.0});
  s.failed.insert(s.failed.end(), {1.0, 1.0});
  s.damage.insert(s.damage.end(), {1.0, 1.0});
  FragmentResult r = s.Find(R);
  REQUIRE(r.fragments.size() == 2);
  CHECK(r.label[top] > 0);
  CHECK(r.label[bottom] > 0);
  // moving toward the body (crushed material driven into it): not fragments
  s.v[3 * top + 2] = -2.0, s.v[3 * bottom + 2] = 2.0;
  CHECK(s.Find(R).fragments.empty());
  // sideways away from the body (+y): a fragment again
  s.v[3 * top + 2] = 0.0, s.v[3 * top + 1] = 1.0, s.x[3 * top + 1] = 0.04 + 3 * DX, s.x[3 * top + 2] = 0.02;
  r = s.Find(R);
  REQUIRE(r.fragments.size() == 1);
  CHECK(r.label[top] == 1);
  CHECK(r.fragments[0].rel_speed == Approx(1.0));
}

TEST_CASE("Fragments do not depend on the particles' order", "[fragments]")
{
  Swarm s;
  const double c0[3] = {0, 0, 0}, u0[3] = {0, 0, 0}, c1[3] = {0.2, 0, 0}, u1[3] = {1, 0, 0}, c2[3] = {-0.1, 0, 0}, u2[3] = {-2, 0, 0};
  s.Block(10, 3, 3, DX, c0, u0, 1.0);
  s.Block(2, 2, 2, DX, c1, u1, 1.0);
  s.Block(3, 3, 1, DX, c2, u2, 1.0);
  const FragmentResult a = s.Find(R);
  REQUIRE(a.fragments.size() == 2);
  CHECK(a.fragments[0].count == 9); // by decreasing mass: the 3 x 3 x 1 piece first
  CHECK(a.fragments[1].count == 8);
  std::vector<int> perm(s.n());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(5));
  Swarm t;
  for (int p : perm) {
    t.x.insert(t.x.end(), s.x.begin() + 3 * p, s.x.begin() + 3 * p + 3);
    t.v.insert(t.v.end(), s.v.begin() + 3 * p, s.v.begin() + 3 * p + 3);
    t.m.push_back(s.m[p]), t.failed.push_back(s.failed[p]), t.damage.push_back(s.damage[p]);
  }
  const FragmentResult b = t.Find(R);
  REQUIRE(b.fragments.size() == 2);
  for (int k = 0; k < 2; ++k) {
    CHECK(b.fragments[k].count == a.fragments[k].count);
    CHECK(b.fragments[k].mass == Approx(a.fragments[k].mass));
    for (int d = 0; d < 3; ++d) CHECK(b.fragments[k].c[d] == Approx(a.fragments[k].c[d]));
  }
  for (int q = 0; q < t.n(); ++q) REQUIRE(b.label[q] == a.label[perm[q]]);
}
