// Cluster-SIMD host loops of the SPH pair passes (see sph_host_cluster.hpp).
// The loop bodies are those of SphRatesKernelT / SphMomentumKernelT with the
// i quantities as vectors over the cluster's members; keep them in step with
// sph_pair_kern.hpp (test_sph_cluster.cpp compares the two).
#include "sph/sph_host_cluster.hpp"

#include <math.h>

#include <algorithm>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "core/status.hpp"
#include "sph/neighbor_list.hpp"
#include "sph/sph_kernel.hpp"
#include "sph/sph_pair_kern.hpp"

namespace {
// Four lanes (AVX2, the x86-64-v3 build). Measured on the development VM:
// eight-lane AVX-512 clusters (-march=x86-64-v4) were no faster (fewer of the
// lanes do work in a larger cluster, and the wide units run slower).
constexpr int VL = SPH_CLUSTER_SIZE;
static_assert(VL == 4, "Sqrt below is written for four lanes");
typedef double vd __attribute__((vector_size(VL * sizeof(double)))); // GCC/Clang vector of doubles

#if defined(__AVX__)
inline vd Sqrt(vd a) { return _mm256_sqrt_pd(a); }
#else
inline vd Sqrt(vd a) { return vd{sqrt(a[0]), sqrt(a[1]), sqrt(a[2]), sqrt(a[3])}; }
#endif

// The members of a cluster in its lanes; empty lanes repeat lane 0's
// particle (their results are dropped).
struct Lanes {
  int m[VL];
  bool real[VL];
  Lanes(const SphClusterView &cl, int c)
  {
    for (int l = 0; l < VL; ++l) {
      const int i = cl.members[VL * (size_t)c + l];
      real[l] = i >= 0;
      m[l] = i >= 0 ? i : cl.members[VL * (size_t)c];
    }
  }
};

inline vd Load(const double *a, int stride, int off, const Lanes &ln)
{
  vd r;
  for (int l = 0; l < VL; ++l) r[l] = a[(size_t)stride * ln.m[l] + off];
  return r;
}

template <int KERNEL>
int RatesCluster(const SphKernelConsts &kc, const SphClusterView &cl, const SphParticles &p, int *n_unc)
{
  const double *SPH_RESTRICT x = p.x;
  const double *SPH_RESTRICT v = p.v;
  const double *SPH_RESTRICT vol = p.vol;
  const int *SPH_RESTRICT nbr = cl.indices;
  int status = RC_STATUS_OK, nu = 0;
  for (int c = 0; c < cl.n_clusters; ++c) {
    const Lanes ln(cl, c);
    const vd xi = Load(x, 3, 0, ln), yi = Load(x, 3, 1, ln), zi = Load(x, 3, 2, ln);
    const vd ui = Load(v, 3, 0, ln), vi = Load(v, 3, 1, ln), wi = Load(v, 3, 2, ln);
    vd axx = {}, ayy = {}, azz = {}, axy = {}, ayz = {}, azx = {};
    vd b0 = {}, b1 = {}, b2 = {}, b3 = {}, b4 = {}, b5 = {}, b6 = {}, b7 = {}, b8 = {};
    const int kbeg = cl.offsets[c], kend = cl.offsets[c + 1];
    for (int k = kbeg; k < kend; ++k) {
      const int j = nbr[k];
      const vd dx = xi - x[3 * j], dy = yi - x[3 * j + 1], dz = zi - x[3 * j + 2];
      vd W, F;
      SphKernelEvalV<KERNEL, vd>(kc, Sqrt(dx * dx + dy * dy + dz * dz), &W, &F);
      const vd w = -F * vol[j];
      const vd wx = w * dx, wy = w * dy, wz = w * dz;
      axx += wx * dx, ayy += wy * dy, azz += wz * dz;
      axy += wx * dy, ayz += wy * dz, azx += wz * dx;
      const vd du = ui - v[3 * j], dv = vi - v[3 * j + 1], dw = wi - v[3 * j + 2];
      b0 += du * wx, b1 += du * wy, b2 += du * wz;
      b3 += dv * wx, b4 += dv * wy, b5 += dv * wz;
      b6 += dw * wx, b7 += dw * wy, b8 += dw * wz;
    }
    for (int l = 0; l < VL; ++l) {
      if (!ln.real[l]) continue;
      const double A[9] = {axx[l], axy[l], azx[l], axy[l], ayy[l], ayz[l], azx[l], ayz[l], azz[l]};
      const double b[9] = {b0[l], b1[l], b2[l], b3[l], b4[l], b5[l], b6[l], b7[l], b8[l]};
      int unc;
      status |= SphRatesFinish(p, ln.m[l], A, b, &unc);
      nu += unc;
    }
  }
  *n_unc = nu;
  return status;
}

template <int FORM, int KERNEL, int ASM>
int MomentumCluster(const SphSettings &s, const SphKernelConsts &kc, double inv_w_dp, double dt_kick, const SphParticles &p,
                    const SphClusterView &cl, double *power)
{
  const double *SPH_RESTRICT x = p.x;
  const double *SPH_RESTRICT v = p.v;
  const double *SPH_RESTRICT mass = p.mass;
  const double *SPH_RESTRICT rho = p.rho;
  const double *SPH_RESTRICT vol = p.vol;
  const double *SPH_RESTRICT cs = p.cs;
  const double *SPH_RESTRICT tsym = p.srho2;
  const double *SPH_RESTRICT tcor = p.scorr;
  const double *SPH_RESTRICT asr = p.as_r;
  const int *SPH_RESTRICT nbr = cl.indices;
  const double h = s.h, eta2 = 0.01 * h * h;
  const double alpha = s.av_alpha, beta = s.av_beta, as_n = s.as_n;
  const double cwc = kc.cw * inv_w_dp; // as SphMomentumKernelT
  int status = RC_STATUS_OK;
  for (int c = 0; c < cl.n_clusters; ++c) {
    const Lanes ln(cl, c);
    const vd xi = Load(x, 3, 0, ln), yi = Load(x, 3, 1, ln), zi = Load(x, 3, 2, ln);
    const vd ui = Load(v, 3, 0, ln), vi = Load(v, 3, 1, ln), wi = Load(v, 3, 2, ln);
    const vd rhoi = Load(rho, 1, 0, ln), ci = Load(cs, 1, 0, ln);
    vd gsx = {}, gsy = {}, gsz = {}, ax = {}, ay = {}, az = {}, pav = {};
    vd grx = {}, gry = {}, grz = {};
    vd avx = {}, avy = {}, avz = {}, asx = {}, asy = {}, asz = {};
    const int kbeg = cl.offsets[c], kend = cl.offsets[c + 1];
    for (int k = kbeg; k < kend; ++k) {
      const int j = nbr[k];
      const vd dx = xi - x[3 * j], dy = yi - x[3 * j + 1], dz = zi - x[3 * j + 2];
      const vd r2 = dx * dx + dy * dy + dz * dz;
      vd f, F;
      SphKernelEvalScaledV<KERNEL, vd>(kc, ASM != SPH_AS_OFF ? cwc : 0.0, Sqrt(r2), &f, &F);
      const double mj = mass[j];
      if (FORM == SPH_MOMENTUM_CORRECTED) {
        const double *Sj = tcor + 9 * j;
        const vd vf = vol[j] * F;
        const vd cx = vf * dx, cy = vf * dy, cz = vf * dz;
        gsx += cx, gsy += cy, gsz += cz;
        ax += Sj[0] * cx + Sj[1] * cy + Sj[2] * cz;
        ay += Sj[3] * cx + Sj[4] * cy + Sj[5] * cz;
        az += Sj[6] * cx + Sj[7] * cy + Sj[8] * cz;
      } else {
        const double *Tj = tsym + 6 * j;
        const vd mf = mj * F;
        const vd cx = mf * dx, cy = mf * dy, cz = mf * dz;
        gsx += cx, gsy += cy, gsz += cz;
        ax += Tj[SXX] * cx + Tj[SXY] * cy + Tj[SZX] * cz;
        ay += Tj[SXY] * cx + Tj[SYY] * cy + Tj[SYZ] * cz;
        az += Tj[SZX] * cx + Tj[SYZ] * cy + Tj[SZZ] * cz;
      }
      if (ASM != SPH_AS_OFF) {
        const vd f2 = f * f;
        vd fq;
        if (ASM == SPH_AS_N4) {
          fq = f2 * f2;
        } else {
          for (int l = 0; l < VL; ++l) fq[l] = pow(f[l], as_n);
        }
        const vd fn = mj * fq * F;
        const double *Rj = asr + 6 * j;
        const vd cx = fn * dx, cy = fn * dy, cz = fn * dz;
        grx += cx, gry += cy, grz += cz;
        asx += Rj[SXX] * cx + Rj[SXY] * cy + Rj[SZX] * cz;
        asy += Rj[SXY] * cx + Rj[SYY] * cy + Rj[SYZ] * cz;
        asz += Rj[SZX] * cx + Rj[SYZ] * cy + Rj[SZZ] * cz;
      }
      const vd du = ui - v[3 * j], dv = vi - v[3 * j + 1], dw = wi - v[3 * j + 2];
      const vd vdx0 = du * dx + dv * dy + dw * dz;
      const vd vdx = vdx0 < 0.0 ? vdx0 : 0.0;
      const vd den = r2 + eta2;
      const vd mpi = 2.0 * mj * h * vdx * (-alpha * 0.5 * (ci + cs[j]) * den + beta * h * vdx) / (den * den * (rhoi + rho[j]));
      const vd mpf = mpi * F;
      pav += mpf * vdx;
      avx -= mpf * dx, avy -= mpf * dy, avz -= mpf * dz;
    }
    for (int l = 0; l < VL; ++l) {
      if (!ln.real[l]) continue;
      const double sums[SPH_MOM_SUMS] = {gsx[l], gsy[l], gsz[l], ax[l],  ay[l],  az[l],  grx[l], gry[l],
                                         grz[l], asx[l], asy[l], asz[l], avx[l], avy[l], avz[l], pav[l]};
      const int i = ln.m[l];
      const double vel_i[3] = {ui[l], vi[l], wi[l]};
      status |= SphMomentumFinish<FORM, ASM>(dt_kick, p, i, sums, rhoi[l], mass[i], vel_i, power + 2 * (size_t)i, power + 2 * (size_t)i + 1);
    }
  }
  return status;
}

template <int FORM, int KERNEL>
int MomentumClusterAs(const SphSettings &s, const SphKernelConsts &kc, double inv_w_dp, double dt_kick, const SphParticles &p,
                      const SphClusterView &cl, double *power)
{
  if (!(s.as_eps > 0.0)) return MomentumCluster<FORM, KERNEL, SPH_AS_OFF>(s, kc, inv_w_dp, dt_kick, p, cl, power);
  if (s.as_n == 4.0) return MomentumCluster<FORM, KERNEL, SPH_AS_N4>(s, kc, inv_w_dp, dt_kick, p, cl, power);
  return MomentumCluster<FORM, KERNEL, SPH_AS_POW>(s, kc, inv_w_dp, dt_kick, p, cl, power);
}
} // namespace

int SphComputeRatesCluster(const SphSettings &s, const SphClusterView &clusters, SphParticles &p, int *n_uncorrected)
{
  if (clusters.n_owned != p.n_owned) return RC_STATUS_NEIGHBOR_OVERFLOW; // lists built for other particles
  for (int i = 0; i < p.n_total; ++i) SphVolumeKernel(p, i);
  const SphKernelConsts kc = SphKernelSetup(s.kernel, s.h);
  int n_unc = 0;
  const int status = kc.kernel == SPH_KERNEL_CUBIC_SPLINE ? RatesCluster<SPH_KERNEL_CUBIC_SPLINE>(kc, clusters, p, &n_unc)
                                                          : RatesCluster<SPH_KERNEL_WENDLAND_C2>(kc, clusters, p, &n_unc);
  if (n_uncorrected) *n_uncorrected = n_unc;
  return status;
}

int SphComputeAccelerationCluster(const SphSettings &s, const SphClusterView &clusters, double dt_kick, SphParticles &p,
                                  SphClusterWork *w, double *av_power_sum, double *as_power_sum)
{
  if (clusters.n_owned != p.n_owned) return RC_STATUS_NEIGHBOR_OVERFLOW;
  for (int i = 0; i < p.n_total; ++i) SphMomentumPrepKernel(s, p, i);
  const SphKernelConsts kc = SphKernelSetup(s.kernel, s.h);
  const double inv_w_dp = 1.0 / SphKernelW(s.kernel, s.spacing, s.h);
  w->power.resize(2 * (size_t)p.n_owned);
  double *pw = w->power.data();
  const bool cubic = kc.kernel == SPH_KERNEL_CUBIC_SPLINE;
  int status;
  if (s.momentum_form == SPH_MOMENTUM_CORRECTED)
    status = cubic ? MomentumClusterAs<SPH_MOMENTUM_CORRECTED, SPH_KERNEL_CUBIC_SPLINE>(s, kc, inv_w_dp, dt_kick, p, clusters, pw)
                   : MomentumClusterAs<SPH_MOMENTUM_CORRECTED, SPH_KERNEL_WENDLAND_C2>(s, kc, inv_w_dp, dt_kick, p, clusters, pw);
  else
    status = cubic ? MomentumClusterAs<SPH_MOMENTUM_SYMMETRIC, SPH_KERNEL_CUBIC_SPLINE>(s, kc, inv_w_dp, dt_kick, p, clusters, pw)
                   : MomentumClusterAs<SPH_MOMENTUM_SYMMETRIC, SPH_KERNEL_WENDLAND_C2>(s, kc, inv_w_dp, dt_kick, p, clusters, pw);
  double av = 0.0, as = 0.0; // in index order, as SphComputeAcceleration
  for (int i = 0; i < p.n_owned; ++i) {
    if (p.pow_av) p.pow_av[i] = pw[2 * i];
    av += pw[2 * i];
    as += pw[2 * i + 1];
  }
  if (av_power_sum) *av_power_sum = av;
  if (as_power_sum) *as_power_sum = as;
  return status;
}
