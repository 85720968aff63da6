// Neighbour lists on the device, the same lists as NeighborListBuild
// (sph/neighbor_list.cpp): every j != i with |x_j - x_i| < radius + skin,
// each list sorted by j, so that every pair sum runs in the host's order.
//
// Cell sort: particles keyed by cell (CUB radix sort, stable, so a cell's
// particles stay in ascending index), cell ranges, a counting pass, an
// exclusive scan for the offsets, and a filling pass that keeps each list
// sorted by insertion. The grid may differ from the host's (cells >= the
// cutoff give the same lists). Build scratch comes from the particle scratch
// pool, which is free between steps.
#include <cub/cub.cuh>

#include <cmath>

#include "backend/cuda_common.cuh"

namespace
{
constexpr int BS = 256;

struct NlGrid {
  double lo[3];
  double cinv;
  int nc[3];
};

__global__ void BBoxKernel(int n, const double *__restrict__ x, unsigned long long *box, int *bad)
{
  typedef cub::BlockReduce<unsigned long long, BS> R;
  __shared__ typename R::TempStorage tmp;
  const int i = blockIdx.x * BS + threadIdx.x;
  for (int d = 0; d < 3; ++d) {
    unsigned long long kmin = ~0ull, kmax = 0ull;
    if (i < n) {
      const double c = x[3 * (size_t)i + d];
      if (c - c != 0.0) atomicMin(bad, i); // NaN or Inf
      kmin = kmax = CudaOrderedKey(c);
    }
    const unsigned long long bmin = R(tmp).Reduce(kmin, CudaMinOp());
    __syncthreads();
    const unsigned long long bmax = R(tmp).Reduce(kmax, CudaMaxOp());
    __syncthreads();
    if (threadIdx.x == 0) {
      atomicMin(&box[d], bmin);
      atomicMax(&box[3 + d], bmax);
    }
  }
}

__device__ __forceinline__ int CellCoord(double c, const NlGrid &g, int d)
{
  long k = (long)((c - g.lo[d]) * g.cinv);
  return (int)(k < 0 ? 0 : (k >= g.nc[d] ? g.nc[d] - 1 : k));
}

__global__ void CellKeyKernel(int n, const double *__restrict__ x, NlGrid g, int *key, int *val)
{
  const int i = blockIdx.x * BS + threadIdx.x;
  if (i >= n) return;
  const double *p = x + 3 * (size_t)i;
  key[i] = (CellCoord(p[2], g, 2) * g.nc[1] + CellCoord(p[1], g, 1)) * g.nc[0] + CellCoord(p[0], g, 0);
  val[i] = i;
}

__global__ void CellRangeKernel(int n, const int *__restrict__ key, int *cstart, int *cend)
{
  const int s = blockIdx.x * BS + threadIdx.x;
  if (s >= n) return;
  const int k = key[s];
  if (s == 0 || key[s - 1] != k) cstart[k] = s;
  if (s == n - 1 || key[s + 1] != k) cend[k] = s + 1;
}

// COUNT: number of neighbours into cnt[i]; else insert them, sorted, into idx[off[i]..].
// Lists of the n owned particles; the cells hold every particle (ghosts too).
template <bool COUNT>
__global__ void NeighborKernel(int n, const double *__restrict__ x, NlGrid g, double cut2, const int *__restrict__ sorted,
                               const int *__restrict__ cstart, const int *__restrict__ cend, int *cnt, const int *__restrict__ off,
                               int *idx)
{
  const int i = blockIdx.x * BS + threadIdx.x;
  if (i >= n) return;
  const double xi = x[3 * (size_t)i], yi = x[3 * (size_t)i + 1], zi = x[3 * (size_t)i + 2];
  const int cx = CellCoord(xi, g, 0), cy = CellCoord(yi, g, 1), cz = CellCoord(zi, g, 2);
  int m = 0;
  int *list = COUNT ? nullptr : idx + off[i];
  for (int kz = max(0, cz - 1); kz <= min(g.nc[2] - 1, cz + 1); ++kz)
    for (int ky = max(0, cy - 1); ky <= min(g.nc[1] - 1, cy + 1); ++ky)
      for (int kx = max(0, cx - 1); kx <= min(g.nc[0] - 1, cx + 1); ++kx) {
        const int cc = (kz * g.nc[1] + ky) * g.nc[0] + kx;
        const int s1 = cend[cc];
        for (int s = cstart[cc]; s < s1; ++s) {
          const int j = sorted[s];
          if (j == i) continue;
          const double dx = x[3 * (size_t)j] - xi, dy = x[3 * (size_t)j + 1] - yi, dz = x[3 * (size_t)j + 2] - zi;
          if (dx * dx + dy * dy + dz * dz < cut2) {
            if (!COUNT) {
              int p = m;
              while (p > 0 && list[p - 1] > j) {
                list[p] = list[p - 1];
                --p;
              }
              list[p] = j;
            }
            ++m;
          }
        }
      }
  if (COUNT) cnt[i] = m;
}

size_t AlignUp(size_t b) { return (b + 255) & ~(size_t)255; }
} // namespace

int CudaDevBuildNeighbors(CudaDev *dev)
{
  // lists of the owned particles [0, n) over all of them [0, nt) (ghosts with several ranks)
  const int n = dev->np, nt = dev->n_total;
  const double radius = dev->setup.nl_radius, skin = dev->setup.nl_skin;
  cudaStream_t st = dev->stream;
  if (!dev->nl_offsets && CudaDevAllocT(dev, &dev->nl_offsets, (size_t)dev->cap + 1, "neighbour offsets")) return 1;
  if (n == 0) {
    RC_CUDA(cudaMemsetAsync(dev->nl_offsets, 0, sizeof(int), st));
    dev->nl_pairs = 0;
    if (!dev->nl_indices && CudaDevAllocT(dev, &dev->nl_indices, 1, "neighbour indices")) return 1;
    RC_CUDA(cudaStreamSynchronize(st));
    return 0;
  }
  const int nblk = (n + BS - 1) / BS, nblk_t = (nt + BS - 1) / BS;

  // ---- bounding box (and a check that every position is finite)
  unsigned long long hbox[6];
  int hbad;
  // The first bytes of the (free) scratch pool hold the box and the flag.
  unsigned long long *dbox = (unsigned long long *)dev->scratch;
  int *dbad = (int *)(dbox + 6);
  {
    unsigned long long init[6] = {~0ull, ~0ull, ~0ull, 0ull, 0ull, 0ull};
    const int big = 0x7fffffff;
    RC_CUDA(cudaMemcpyAsync(dbox, init, sizeof(init), cudaMemcpyHostToDevice, st));
    RC_CUDA(cudaMemcpyAsync(dbad, &big, sizeof(int), cudaMemcpyHostToDevice, st));
    BBoxKernel<<<nblk_t, BS, 0, st>>>(nt, dev->x, dbox, dbad);
    RC_CUDA_LAUNCHED("BBoxKernel");
    RC_CUDA(cudaMemcpyAsync(hbox, dbox, sizeof(hbox), cudaMemcpyDeviceToHost, st));
    RC_CUDA(cudaMemcpyAsync(&hbad, dbad, sizeof(int), cudaMemcpyDeviceToHost, st));
    RC_CUDA(cudaStreamSynchronize(st));
  }
  if (hbad != 0x7fffffff) return CudaDevFailMsg(dev, "Neighbour list: particle %d has a non-finite position", hbad);
  double lo[3], hi[3];
  for (int d = 0; d < 3; ++d) lo[d] = CudaOrderedValue(hbox[d]), hi[d] = CudaOrderedValue(hbox[3 + d]);

  // ---- grid: cells of at least the cutoff, enlarged while there would be
  // more than 4 cells per particle (the cell arrays live in the scratch pool).
  const double cutoff = radius + skin;
  double cell = cutoff;
  double ncells;
  for (;;) {
    ncells = 1.0;
    for (int d = 0; d < 3; ++d) ncells *= std::floor((hi[d] - lo[d]) / cell) + 1.0;
    if (ncells <= 4.0 * nt + 64.0) break;
    cell *= 1.26;
  }
  NlGrid g;
  for (int d = 0; d < 3; ++d) g.lo[d] = lo[d], g.nc[d] = (int)std::floor((hi[d] - lo[d]) / cell) + 1;
  g.cinv = 1.0 / cell;
  const int ncell = g.nc[0] * g.nc[1] * g.nc[2];
  int bits = 1;
  while (bits < 31 && (1 << bits) < ncell) ++bits;

  // ---- scratch: keys, values (in and out), counts, cell ranges, CUB temporaries
  size_t sort_bytes = 0, scan_bytes = 0;
  RC_CUDA(cub::DeviceRadixSort::SortPairs(nullptr, sort_bytes, (int *)nullptr, (int *)nullptr, (int *)nullptr, (int *)nullptr, nt, 0, bits,
                                          st));
  RC_CUDA(cub::DeviceScan::ExclusiveSum(nullptr, scan_bytes, (int *)nullptr, (int *)nullptr, n + 1, st));
  const size_t tmp_bytes = std::max(sort_bytes, scan_bytes);
  const size_t ints_b = AlignUp(sizeof(int) * (size_t)nt), cells_b = AlignUp(sizeof(int) * (size_t)ncell);
  const size_t need = 4 * ints_b + AlignUp(sizeof(int) * ((size_t)n + 1)) + 2 * cells_b + AlignUp(tmp_bytes);
  const size_t pool = 22 * sizeof(double) * (size_t)dev->cap;
  char *base = (char *)dev->scratch;
  if (need > pool) {
    if (dev->nl_tmp_bytes < need) {
      CudaDevFree(dev, dev->nl_tmp);
      dev->nl_tmp = nullptr;
      dev->nl_tmp_bytes = 0;
      if (CudaDevAlloc(dev, &dev->nl_tmp, need, "neighbour-list build scratch")) return 1;
      dev->nl_tmp_bytes = need;
    }
    base = (char *)dev->nl_tmp;
  }
  int *key_in = (int *)base;
  int *val_in = (int *)(base + ints_b);
  int *key_out = (int *)(base + 2 * ints_b);
  int *val_out = (int *)(base + 3 * ints_b);
  int *cnt = (int *)(base + 4 * ints_b);
  int *cstart = (int *)(base + 4 * ints_b + AlignUp(sizeof(int) * ((size_t)n + 1)));
  int *cend = (int *)((char *)cstart + cells_b);
  void *tmp = (char *)cend + cells_b;

  CellKeyKernel<<<nblk_t, BS, 0, st>>>(nt, dev->x, g, key_in, val_in);
  RC_CUDA_LAUNCHED("CellKeyKernel");
  size_t tb = tmp_bytes;
  RC_CUDA(cub::DeviceRadixSort::SortPairs(tmp, tb, key_in, key_out, val_in, val_out, nt, 0, bits, st));
  RC_CUDA(cudaMemsetAsync(cstart, 0, sizeof(int) * (size_t)ncell, st));
  RC_CUDA(cudaMemsetAsync(cend, 0, sizeof(int) * (size_t)ncell, st));
  CellRangeKernel<<<nblk_t, BS, 0, st>>>(nt, key_out, cstart, cend);
  RC_CUDA_LAUNCHED("CellRangeKernel");
  const double cut2 = cutoff * cutoff;
  RC_CUDA(cudaMemsetAsync(cnt + n, 0, sizeof(int), st));
  NeighborKernel<true><<<nblk, BS, 0, st>>>(n, dev->x, g, cut2, val_out, cstart, cend, cnt, nullptr, nullptr);
  RC_CUDA_LAUNCHED("NeighborKernel<count>");
  tb = tmp_bytes;
  RC_CUDA(cub::DeviceScan::ExclusiveSum(tmp, tb, cnt, dev->nl_offsets, n + 1, st));
  int total = 0;
  RC_CUDA(cudaMemcpyAsync(&total, dev->nl_offsets + n, sizeof(int), cudaMemcpyDeviceToHost, st));
  RC_CUDA(cudaStreamSynchronize(st));
  if (total < 0) return CudaDevFailMsg(dev, "Neighbour list: more than 2^31 pairs on one GPU");
  if ((size_t)total > dev->nl_cap || !dev->nl_indices) {
    // A little headroom: lists grow slowly as the beam deforms.
    const size_t cap = (size_t)total + (size_t)total / 32 + 1024;
    CudaDevFree(dev, dev->nl_indices);
    dev->nl_indices = nullptr;
    dev->nl_cap = 0;
    if (CudaDevAllocT(dev, &dev->nl_indices, cap, "neighbour indices")) return 1;
    dev->nl_cap = cap;
    dev->graph_valid = false; // the step's launches hold the list pointer
  }
  NeighborKernel<false><<<nblk, BS, 0, st>>>(n, dev->x, g, cut2, val_out, cstart, cend, nullptr, dev->nl_offsets, dev->nl_indices);
  RC_CUDA_LAUNCHED("NeighborKernel<fill>");
  RC_CUDA(cudaMemcpyAsync(dev->xb, dev->x, 3 * sizeof(double) * (size_t)nt, cudaMemcpyDeviceToDevice, st));
  RC_CUDA(cudaStreamSynchronize(st));
  dev->nl_pairs = (size_t)total;
  return 0;
}
