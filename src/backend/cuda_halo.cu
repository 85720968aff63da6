// Ghost fields of the CUDA backend on several MPI ranks (solver/halo.hpp):
// the send lists' fields gathered on the device into one packed buffer and
// copied to the host (the ranks exchange them there, ParHaloSendRecv),
// and what came back scattered into the ghost slots. The packed layout is
// halo.cpp's: per particle, the fields one after the other.
#include "backend/cuda_common.cuh"

namespace
{
constexpr int BS = 256;
constexpr int MAX_FIELDS = 6;
static_assert(ParticleHaloFieldCount(PF_HALO_RATES, true) <= MAX_FIELDS && ParticleHaloFieldCount(PF_HALO_MOMENTUM, true) <= MAX_FIELDS,
              "CUDA halo: more ghost fields in the particle-field table than HaloFields holds");

struct HaloFields {
  int nf = 0, stride = 0;
  double *a[MAX_FIELDS];
  int bs[MAX_FIELDS];
  void Add(double *p, int b)
  {
    a[nf] = p, bs[nf] = b, stride += b;
    ++nf;
  }
};

// The scratch-pool slot of a POOL row that a ghost exchange sends: A^-1
// lives in bufB from the rates pass to the prepass (the only one; checked below).
constexpr bool HaloPoolRowsKnown()
{
  for (int q = 0; q < PF_COUNT; ++q)
    if (PARTICLE_FIELDS[q].dev == PF_DEV_POOL && PARTICLE_FIELDS[q].halo != PF_HALO_NONE && q != PF_ainv) return false;
  return true;
}
static_assert(HaloPoolRowsKnown(), "CUDA halo: a scratch-pool row is exchanged whose pool slot HaloFieldArray does not know");
double *HaloFieldArray(CudaDev *dev, int q)
{
  if (q == PF_ainv) return dev->bufB;
  return *CudaDevOwnArray(dev, q);
}

// The fields SolverNeighbors (RATES) and SolverHaloMomentum (MOMENTUM) send:
// the halo column of the particle-field table, in its order, as halo.cpp's.
HaloFields Fields(const CudaDev *dev, int kind)
{
  HaloFields f;
  const unsigned k = kind == CUDA_HALO_RATES ? PF_HALO_RATES : PF_HALO_MOMENTUM;
  const bool corrected = dev->setup.sph.momentum_form == SPH_MOMENTUM_CORRECTED;
  for (int q = 0; q < PF_COUNT; ++q)
    if (ParticleFieldInHalo(q, k, corrected)) f.Add(HaloFieldArray(const_cast<CudaDev *>(dev), q), PARTICLE_FIELDS[q].comps);
  return f;
}

__global__ void PackKernel(int n, const int *idx, HaloFields f, double *out)
{
  const int k = blockIdx.x * BS + threadIdx.x;
  if (k >= n) return;
  const size_t p = idx[k];
  double *o = out + (size_t)f.stride * k;
  for (int q = 0; q < f.nf; ++q)
    for (int c = 0; c < f.bs[q]; ++c) *o++ = f.a[q][f.bs[q] * p + c];
}

__global__ void UnpackKernel(int n, int first, HaloFields f, const double *in)
{
  const int k = blockIdx.x * BS + threadIdx.x;
  if (k >= n) return;
  const size_t p = (size_t)first + k;
  const double *o = in + (size_t)f.stride * k;
  for (int q = 0; q < f.nf; ++q)
    for (int c = 0; c < f.bs[q]; ++c) f.a[q][f.bs[q] * p + c] = *o++;
}
} // namespace

int CudaDevHaloStride(const CudaDev *dev, int kind) { return Fields(dev, kind).stride; }

int CudaDevHaloPack(CudaDev *dev, int kind, double *to_left, double *to_right)
{
  const HaloFields f = Fields(dev, kind);
  const int n = dev->nsend[0] + dev->nsend[1];
  cudaStream_t st = dev->stream;
  if ((size_t)f.stride * n > (size_t)dev->cap_halo_sbuf) return CudaDevFailMsg(dev, "CUDA backend: halo send buffer too small");
  if (n > 0) {
    PackKernel<<<(n + BS - 1) / BS, BS, 0, st>>>(n, dev->halo_idx, f, dev->halo_sbuf);
    RC_CUDA_LAUNCHED("PackKernel");
    const size_t n0 = (size_t)f.stride * dev->nsend[0], n1 = (size_t)f.stride * dev->nsend[1];
    if (n0) RC_CUDA(cudaMemcpyAsync(to_left, dev->halo_sbuf, n0 * sizeof(double), cudaMemcpyDeviceToHost, st));
    if (n1) RC_CUDA(cudaMemcpyAsync(to_right, dev->halo_sbuf + n0, n1 * sizeof(double), cudaMemcpyDeviceToHost, st));
  }
  // the host reads the buffers next
  RC_CUDA(cudaStreamSynchronize(st));
  return 0;
}

int CudaDevHaloUnpack(CudaDev *dev, int kind, const double *from_left, const double *from_right)
{
  const HaloFields f = Fields(dev, kind);
  const int n = dev->nrecv[0] + dev->nrecv[1];
  cudaStream_t st = dev->stream;
  if (n == 0) return 0;
  if ((size_t)f.stride * n > (size_t)dev->cap_halo_rbuf) return CudaDevFailMsg(dev, "CUDA backend: halo receive buffer too small");
  if (dev->n_total != dev->np + n) return CudaDevFailMsg(dev, "CUDA backend: %d ghosts received, %d ghost slots", n, dev->n_total - dev->np);
  const size_t n0 = (size_t)f.stride * dev->nrecv[0], n1 = (size_t)f.stride * dev->nrecv[1];
  // pageable host memory: each copy has read its source when the call returns
  if (n0) RC_CUDA(cudaMemcpyAsync(dev->halo_rbuf, from_left, n0 * sizeof(double), cudaMemcpyHostToDevice, st));
  if (n1) RC_CUDA(cudaMemcpyAsync(dev->halo_rbuf + n0, from_right, n1 * sizeof(double), cudaMemcpyHostToDevice, st));
  // ghosts from the left first, then from the right (halo.cpp's slots)
  UnpackKernel<<<(n + BS - 1) / BS, BS, 0, st>>>(n, dev->np, f, dev->halo_rbuf);
  RC_CUDA_LAUNCHED("UnpackKernel");
  return 0;
}
