// The linear spring-dashpot law over a batch of pairs (linear_batch.hpp has the equations,
// units and references): every expression written as LinearSpringDashpot::evaluate(),
// contactFrame(), tangentialSpringForce() and frameForce() write it, so that each value rounds
// the same.
#include "linear_batch.hpp"

#include <cmath>

namespace liqcrit::sim {

namespace {

// The one loop, inlined into a baseline (SSE2 on x86-64), an AVX2 and an AVX-512 build of it;
// none contracts a multiply-add (-ffp-contract=off) nor reorders a sum, and each lane does the
// scalar arithmetic (IEEE, correctly rounded sqrt and division). The grains' values are
// gathered in the loop.
using PairConstants = LinearSpringDashpot::PairConstants;
using PairState = LinearSpringDashpot::PairState;
[[gnu::always_inline]] inline void linearPairLoop(
    std::size_t k0, std::size_t k1, double kn, double kt, double gammaTRatio, double dt,
    const std::uint32_t* __restrict pi, const std::uint32_t* __restrict pj,
    const double* __restrict sx, const double* __restrict x, const double* __restrict z,
    const double* __restrict vx, const double* __restrict vz, const double* __restrict w,
    const double* __restrict r, const PairConstants* __restrict pc, PairState* __restrict st,
    double* __restrict fxs, double* __restrict fzs, double* __restrict tis,
    double* __restrict tjs) {
  for (std::size_t k = k0; k < k1; ++k) {
    // the geometry as the pair loop's PairGeometry holds it, then contactFrame
    const std::uint32_t a = pi[k], b = pj[k];
    const double dx = x[b] + sx[k] - x[a], dz = z[b] - z[a], ri = r[a], rj = r[b];
    const double dvx = vx[a] - vx[b], dvz = vz[a] - vz[b];
    const double rsum = ri + rj;
    const double d2 = dx * dx + dz * dz;
    const bool touching = d2 < rsum * rsum;
    const double d = std::sqrt(d2);
    const double inv = 1.0 / d;
    const double nx = dx * inv;
    const double nz = dz * inv;
    const double tx = -nz;
    const double tz = nx;
    const double delta = rsum - d;
    const double li = ri - 0.5 * delta;
    const double lj = rj - 0.5 * delta;
    const double vn = dvx * nx + dvz * nz;
    const double vt = dvx * tx + dvz * tz + w[a] * li + w[b] * lj;
    // the normal force
    const double gammaN = pc[k].gammaN;
    double fn = kn * delta + gammaN * vn;
    fn = fn > 0.0 ? fn : 0.0;
    // tangentialSpringForce(xi, kt, gammaTRatio * gammaN, vt, dt, pair friction * fn)
    const double gammaT = gammaTRatio * gammaN;
    const double fmax = pc[k].friction * fn;
    const double xiStick = st[k].xi + vt * dt;
    const double ftStick = -kt * xiStick - gammaT * vt;
    const double ftSlide = std::copysign(fmax, ftStick);
    const double xiSlide = -(ftSlide + gammaT * vt) / kt;
    const bool sliding = std::fabs(ftStick) > fmax;
    const double ft = sliding ? ftSlide : ftStick;
    const double xiNew = sliding ? xiSlide : xiStick;
    // frameForce; a pair apart: no force, and a fresh spring
    fxs[k] = touching ? -fn * nx + ft * tx : 0.0;
    fzs[k] = touching ? -fn * nz + ft * tz : 0.0;
    tis[k] = touching ? li * ft : 0.0;
    tjs[k] = touching ? lj * ft : 0.0;
    st[k].xi = touching ? xiNew : 0.0;
  }
}

#define LIQCRIT_LINEAR_PAIR_LOOP_PARAMETERS                                                     \
  std::size_t k0, std::size_t k1, double kn, double kt, double gammaTRatio, double dt,          \
      const std::uint32_t *__restrict pi, const std::uint32_t *__restrict pj,                   \
      const double *__restrict sx, const double *__restrict x, const double *__restrict z,      \
      const double *__restrict vx, const double *__restrict vz, const double *__restrict w,     \
      const double *__restrict r, const PairConstants *__restrict pc, PairState *__restrict st, \
      double *__restrict fxs, double *__restrict fzs, double *__restrict tis,                   \
      double *__restrict tjs
#define LIQCRIT_LINEAR_PAIR_LOOP_ARGUMENTS \
  k0, k1, kn, kt, gammaTRatio, dt, pi, pj, sx, x, z, vx, vz, w, r, pc, st, fxs, fzs, tis, tjs

void linearPairLoopBaseline(LIQCRIT_LINEAR_PAIR_LOOP_PARAMETERS) {
  linearPairLoop(LIQCRIT_LINEAR_PAIR_LOOP_ARGUMENTS);
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) void linearPairLoopAvx2(LIQCRIT_LINEAR_PAIR_LOOP_PARAMETERS) {
  linearPairLoop(LIQCRIT_LINEAR_PAIR_LOOP_ARGUMENTS);
}
__attribute__((target("avx512f"))) void linearPairLoopAvx512(LIQCRIT_LINEAR_PAIR_LOOP_PARAMETERS) {
  linearPairLoop(LIQCRIT_LINEAR_PAIR_LOOP_ARGUMENTS);
}
#endif

#undef LIQCRIT_LINEAR_PAIR_LOOP_PARAMETERS
#undef LIQCRIT_LINEAR_PAIR_LOOP_ARGUMENTS

}  // namespace

bool linearKernelAvailable(LinearKernel kernel) {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  switch (kernel) {
    case LinearKernel::kAvx2:
      return avx2;
    case LinearKernel::kAvx512:
      return avx512;
    default:
      return true;
  }
#else
  return kernel == LinearKernel::kBest || kernel == LinearKernel::kBaseline;
#endif
}

void evaluateLinearPairs(const LinearSpringDashpot& law, double dt, const LinearPairArrays& p,
                         std::size_t k0, std::size_t k1, LinearKernel kernel) {
  // The kernel reads gamma_n, the pair's friction and xi alone: a new pair constant or state
  // must reach it too.
  static_assert(sizeof(PairConstants) == 2 * sizeof(double) && sizeof(PairState) == sizeof(double),
                "the linear law's pair data changed: extend linear_batch.cpp with it");
  auto run = [&](auto loop) {
    loop(k0, k1, law.kn, law.kt, law.gammaTRatio, dt, p.i, p.j, p.shiftX, p.x, p.z, p.vx, p.vz,
         p.spin, p.radius, p.constants, p.state, p.fx, p.fz, p.ti, p.tj);
  };
#if defined(__x86_64__) && defined(__GNUC__)
  // The best build the CPU has, or the one asked for (the baseline where the CPU lacks it).
  const bool best = kernel == LinearKernel::kBest;
  if ((best || kernel == LinearKernel::kAvx512) && linearKernelAvailable(LinearKernel::kAvx512))
    return run(linearPairLoopAvx512);
  if ((best || kernel == LinearKernel::kAvx2) && linearKernelAvailable(LinearKernel::kAvx2))
    return run(linearPairLoopAvx2);
#endif
  (void)kernel;
  run(linearPairLoopBaseline);
}

}  // namespace liqcrit::sim
