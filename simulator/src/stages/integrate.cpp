// Velocity Verlet (kick-drift-kick) for the free grains and the top wall.
//   v(t + dt/2) = v(t) + (dt/2) F(t)/m          w(t + dt/2) = w(t) + (dt/2) T(t)/I
//   x(t + dt)   = x(t) + dt v(t + dt/2)         angle(t + dt) = angle(t) + dt w(t + dt/2)
//   v(t + dt)   = v(t + dt/2) + (dt/2) F(t + dt)/m
// Velocity-dependent (dashpot) forces are evaluated with the half-step velocities, as most DEM
// codes do; without damping the scheme is symplectic (energy error bounded, O(dt^2)).
// Units: m, s, kg/m, N/m. Discs: I = m r^2 / 2. Reference: Allen & Tildesley, Computer
// Simulation of Liquids (2nd ed., 2017), section 3.2.
#include <omp.h>

#include <algorithm>
#include <cstring>
#include <limits>

#include "../world_state.hpp"

namespace liqcrit::sim {

namespace {

// body(t) for every thread t of nt: in an OpenMP parallel region, or called directly when
// nt == 1 (a region of one thread still costs a call into the runtime and its thread state:
// about 3% of the drained scene's one-thread step, measured).
template <class Body>
void forEachThread(int nt, Body&& body) {
  if (nt == 1) {
    body(0);
    return;
  }
#pragma omp parallel num_threads(nt)
  body(omp_get_thread_num());
}

// Top wall: the vertical servo. The wall is a rigid body of mass M carrying the applied load:
//   M dv_z/dt = F_z(grains) + F_z(fluid) - sigma_n lx - M g
// so on average the grains push back with sigma_n lx. While compacting, |v_z| is capped so the
// wall does not crash into the loose packing.
double topWallAcceleration(const World::State& s) {
  if (s.top.mass <= 0.0) return 0.0;
  const double load = s.scene.shear.normal_stress * s.lx;
  return (s.top.contactFz + s.top.fluidFz - load) / s.top.mass - s.scene.grains.gravity;
}

void kickTopWall(World::State& s, double h) {
  if (s.top.mass <= 0.0) return;
  s.top.vz += h * topWallAcceleration(s);
  if (s.phase == Phase::kCompaction) {
    const double cap = s.scene.shear.compaction_speed;
    s.top.vz = std::clamp(s.top.vz, -cap, cap);
  }
}

// Half kick and drift of grains [k0, k1). Returns the largest squared displacement since the
// last rebuild, or NaN when one is NaN (a NaN position must trigger the rebuild, which stops
// the run). The update is restrict-qualified so that its loop vectorises; the maximum is taken
// in a second pass, four grains at a time with the GCC/Clang vector extension (GCC vectorises
// no floating-point maximum without fast-math, and the scalar pass was half of this function's
// time). Each lane does the scalar arithmetic (no contraction: -ffp-contract=off), and a maximum
// does not depend on its order, so the values are those of one scalar loop. An AVX-512 and an
// AVX2 clone are chosen at run time.
typedef double Double4 __attribute__((vector_size(32)));
typedef long long Long4 __attribute__((vector_size(32)));

__attribute__((target_clones("avx512f", "avx2", "default"))) double kickDrift(
    long k0, long k1, double h, double dt, double* __restrict x, double* __restrict z,
    double* __restrict vx, double* __restrict vz, double* __restrict w, double* __restrict a,
    const double* __restrict fx, const double* __restrict fz, const double* __restrict tq,
    const double* __restrict im, const double* __restrict ii, const double* __restrict x0,
    const double* __restrict z0) {
  for (long k = k0; k < k1; ++k) {
    vx[k] += h * fx[k] * im[k];
    vz[k] += h * fz[k] * im[k];
    w[k] += h * tq[k] * ii[k];
    x[k] += dt * vx[k];
    z[k] += dt * vz[k];
    a[k] += dt * w[k];
  }
  Double4 max4 = {0.0, 0.0, 0.0, 0.0};
  Long4 nan4 = {0, 0, 0, 0};
  long k = k0;
  for (; k + 4 <= k1; k += 4) {
    Double4 xs, zs, xr, zr;
    std::memcpy(&xs, x + k, sizeof xs);
    std::memcpy(&zs, z + k, sizeof zs);
    std::memcpy(&xr, x0 + k, sizeof xr);
    std::memcpy(&zr, z0 + k, sizeof zr);
    const Double4 ex = xs - xr, ez = zs - zr;
    const Double4 d2 = ex * ex + ez * ez;
    max4 = d2 > max4 ? d2 : max4;
    nan4 |= d2 != d2;
  }
  double maxD2 = 0.0;
  bool nan = false;
  for (int l = 0; l < 4; ++l) {
    maxD2 = max4[l] > maxD2 ? max4[l] : maxD2;
    nan |= nan4[l] != 0;
  }
  for (; k < k1; ++k) {
    const double ex = x[k] - x0[k], ez = z[k] - z0[k];
    const double d2 = ex * ex + ez * ez;
    maxD2 = d2 > maxD2 ? d2 : maxD2;
    nan |= d2 != d2;
  }
  return nan ? std::numeric_limits<double>::quiet_NaN() : maxD2;
}

// The second half kick of grains [k0, k1) (clones as kickDrift's).
__attribute__((target_clones("avx512f", "avx2", "default"))) void kick(
    long k0, long k1, double h, double* __restrict vx, double* __restrict vz, double* __restrict w,
    const double* __restrict fx, const double* __restrict fz, const double* __restrict tq,
    const double* __restrict im, const double* __restrict ii) {
  for (long k = k0; k < k1; ++k) {
    vx[k] += h * fx[k] * im[k];
    vz[k] += h * fz[k] * im[k];
    w[k] += h * tq[k] * ii[k];
  }
}

}  // namespace

void integratePositions(World::State& s) {
  const double dt = s.scales.timeStep, h = 0.5 * dt;
  GrainArrays& g = s.g;
  double* x = g.x.data();
  double* z = g.z.data();
  double* vx = g.vx.data();
  double* vz = g.vz.data();
  double* w = g.spin.data();
  double* a = g.angle.data();
  const double* fx = g.fx.data();
  const double* fz = g.fz.data();
  const double* tq = g.torque.data();
  const double* im = g.invMass.data();
  const double* ii = g.invInertia.data();
  const double* x0 = g.x0.data();
  const double* z0 = g.z0.data();
  // Even blocks of grains: the integration costs the same per grain, whereas the force blocks
  // (freeBlockBegin) are balanced by pairs. In compaction, where the loose top has few pairs a
  // grain, this was 5% of the two-thread run (0.82 against 0.86 s wall, 3 repeats each, 13,440
  // grains; shear unchanged). Per-grain updates and a maximum: the same bits for any blocks.
  const int nt = stepThreads(s);
  s.blockMax.resize(static_cast<std::size_t>(nt));
  double* blockMax = s.blockMax.data();
  forEachThread(nt, [&](int t) {
    const long k1 = static_cast<long>(blockBegin(s.nFree, nt, t + 1));
    const long k0 = static_cast<long>(blockBegin(s.nFree, nt, t));
    blockMax[t] = kickDrift(k0, k1, h, dt, x, z, vx, vz, w, a, fx, fz, tq, im, ii, x0, z0);
  });
  s.freeMaxDisplacement2 = 0.0;
  for (int t = 0; t < nt; ++t) {
    const double b = blockMax[t];
    if (b > s.freeMaxDisplacement2 || b != b) s.freeMaxDisplacement2 = b;
  }
  // Top wall: half kick with last step's forces, then rigid drift of its grains.
  kickTopWall(s, h);
  s.top.vx = s.phase == Phase::kShear ? s.scene.shear.velocity : 0.0;
  s.top.z += dt * s.top.vz;
  const std::size_t topBegin = s.nFree + s.nBottom;
  for (std::size_t k = topBegin; k < g.size(); ++k) {
    g.x[k] += dt * s.top.vx;
    g.z[k] += dt * s.top.vz;
    g.vx[k] = s.top.vx;
    g.vz[k] = s.top.vz;
  }
  s.time += dt;
}

void kickFreeGrains(World::State& s, std::size_t k0, std::size_t k1) {
  GrainArrays& g = s.g;
  kick(static_cast<long>(k0), static_cast<long>(k1), 0.5 * s.scales.timeStep, g.vx.data(),
       g.vz.data(), g.spin.data(), g.fx.data(), g.fz.data(), g.torque.data(), g.invMass.data(),
       g.invInertia.data());
}

void integrateVelocities(World::State& s) {
  const double h = 0.5 * s.scales.timeStep;
  GrainArrays& g = s.g;
  if (!s.freeKicked) {  // else the contact loop kicked the free grains (World::State)
    const int nt = stepThreads(s);
    forEachThread(nt, [&](int t) {
      kickFreeGrains(s, blockBegin(s.nFree, nt, t), blockBegin(s.nFree, nt, t + 1));
    });
  }
  s.freeKicked = false;
  kickTopWall(s, h);
  const std::size_t topBegin = s.nFree + s.nBottom;
  for (std::size_t k = topBegin; k < g.size(); ++k) g.vz[k] = s.top.vz;
  s.top.sumShear += -s.top.contactFx;
  s.top.sumNormal += s.top.contactFz;
  s.top.sumSteps += 1;
}

}  // namespace liqcrit::sim
