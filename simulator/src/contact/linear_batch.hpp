// The linear spring-dashpot law (contact/linear_spring_dashpot.hpp) over a batch of pairs,
// without branches, for the pair loop (compute_contacts.cpp). For each pair, with the contact
// frame of contact_law.hpp (n, t, delta, l_i, l_j, v_n, v_t):
//
//   f_n = max(0, k_n delta + gamma_n v_n)
//   xi <- xi + v_t dt ;  f_t = -k_t xi - gamma_t v_t ;  gamma_t = r_gamma gamma_n
//   if |f_t| > mu f_n:  f_t = mu f_n sgn(f_t),  xi = -(f_t + gamma_t v_t) / k_t
//   F_i = -f_n n + f_t t,  torque_i = l_i f_t,  torque_j = l_j f_t ;  all 0 and xi = 0 apart
//
// Units (per unit depth): k in N/m^2, gamma in N s/m^2, forces in N/m, torques in N, xi in m.
// References: Cundall & Strack 1979 (Geotechnique 29, 47); Luding 2008 (Granular Matter 10,
// 235). The same operations in the same order as LinearSpringDashpot::evaluate(), both
// outcomes of each test computed and one selected, so the bits are those of evaluate() (the
// build contracts no multiply-add); the loop then vectorises, and it is built for AVX-512 and
// AVX2 as well as for the baseline, chosen at run time by what the CPU has (the build assumes no
// more than the baseline). tests/sim/test_pair_batch.cpp compares it
// with evaluate() pair by pair and over whole runs.
#pragma once

#include <cstddef>
#include <cstdint>

#include "liqcrit/sim/contact/linear_spring_dashpot.hpp"

namespace liqcrit::sim {

// The pair list's and the grains' arrays as the pair loop reads them (world_state.hpp): pair k
// joins grains i[k] and j[k], j seen in i's image shifted by shiftX[k].
struct LinearPairArrays {
  const std::uint32_t *i, *j;
  const double* shiftX;
  const double *x, *z, *vx, *vz, *spin, *radius;
  const LinearSpringDashpot::PairConstants* constants;
  LinearSpringDashpot::PairState* state;  // read and updated
  double *fx, *fz, *ti, *tj;              // force on i, torques on i and j
};

// Which build of the kernel runs: the best the CPU has (AVX-512, else AVX2, else the baseline),
// or one of them (the tests run each the CPU has; one it lacks runs the baseline).
enum class LinearKernel { kBest, kBaseline, kAvx2, kAvx512 };
bool linearKernelAvailable(LinearKernel kernel);

// Pairs [k0, k1) with time step dt: each pair's force and torques, and its state updated.
void evaluateLinearPairs(const LinearSpringDashpot& law, double dt, const LinearPairArrays& p,
                         std::size_t k0, std::size_t k1, LinearKernel kernel = LinearKernel::kBest);

}  // namespace liqcrit::sim
