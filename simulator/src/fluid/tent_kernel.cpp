// The batched padded tent stencils (tent_kernel.hpp), written without branches so that the
// compiler vectorises the loop.
#include "liqcrit/sim/fluid/tent_kernel.hpp"

#include <cmath>
#include <vector>

namespace liqcrit::sim::fluid {

namespace {

struct BatchArgs {
  double invDx, invDz, zBottom, zTop, nx;
  int nxMax, nzMax, width;
};

// One loop over the grains; returns false if some x lies more than one period outside the box
// (then the stencils of those grains are not valid and the caller redoes them). In padded
// coordinates s = x / dx + 1/2 one period is nx: s in [-nx, 2 nx) is brought into [0, nx] by
// adding or subtracting nx once (s = nx itself gives the ghost column, fx = 0). Lane-wise IEEE
// arithmetic: the AVX-512 and AVX2 clones give the same bits as the default one.
__attribute__((target_clones("avx512f", "avx2", "default"))) bool paddedLoop(
    const BatchArgs& a, std::size_t n, const double* x, const double* z, std::uint32_t* base,
    double* fx, double* fz) {
  int outside = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const double s = x[p] * a.invDx + 0.5;
    outside |= static_cast<int>(s < -a.nx) | static_cast<int>(!(s < 2.0 * a.nx));
    // The shifts are selected, not the arithmetic, so the loop needs no branch.
    double sx = s - (s >= a.nx ? a.nx : 0.0);
    sx += sx < 0.0 ? a.nx : 0.0;
    double zc = z[p] < a.zBottom ? a.zBottom : z[p];
    zc = zc > a.zTop ? a.zTop : zc;
    const double sz = (zc - a.zBottom) * a.invDz + 0.5;
    int j = static_cast<int>(sx);
    int k = static_cast<int>(sz);
    j = j < 0 ? 0 : (j > a.nxMax ? a.nxMax : j);  // memory safety for grains flagged outside
    k = k < 0 ? 0 : (k > a.nzMax ? a.nzMax : k);
    fx[p] = sx - static_cast<double>(j);
    fz[p] = sz - static_cast<double>(k);
    base[p] = static_cast<std::uint32_t>(k * a.width + j);
  }
  return outside == 0;
}

}  // namespace

void TentKernel::operator()(std::size_t n, const double* x, const double* z,
                            StencilArrays& out) const {
  out.resize(n);
  const BatchArgs a{invDx_,
                    invDz_,
                    zBottom_,
                    zTop_,
                    static_cast<double>(nx_),
                    static_cast<int>(nx_),
                    static_cast<int>(nz_),
                    static_cast<int>(nx_ + 2)};
  if (paddedLoop(a, n, x, z, out.base.data(), out.fx.data(), out.fz.data())) return;
  // Some x lies more than a period outside the box: the loop again on positions wrapped into it.
  thread_local std::vector<double> wrapped;
  wrapped.assign(x, x + n);
  for (double& v : wrapped) v -= lx_ * std::floor(v / lx_);
  paddedLoop(a, n, wrapped.data(), z, out.base.data(), out.fx.data(), out.fz.data());
}

}  // namespace liqcrit::sim::fluid
