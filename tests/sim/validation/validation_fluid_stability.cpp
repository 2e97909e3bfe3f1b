// Stability stress test of the coupled grain-fluid step (docs/fluid.md): permeability 1e-18 to
// 1e-6 m^2, compressibility 1e-12 to 1e-7 1/Pa, time step up to the DEM limit, drained and
// undrained. A minimal explicit "DEM" stands in for the world: every grain is tied to its
// lattice site by a spring of the contact stiffness (k_n = kappa sigma_n, kappa = 1e3: the
// stiffest shipped scene, undrained.ini; docs/physics.md section 1.5) and integrated by velocity
// Verlet with the fluid force of the grid model, in the world's order (positions, fluid step,
// forces, velocities). Started from random velocities with the walls at rest, the total energy
// (kinetic + springs + fluid storage sum 1/2 beta Phi A P^2) can only fall (Darcy dissipation and
// L-stable damping) up to the Verlet energy error; a run fails on NaN or when the energy grows
// beyond 2x its start.
// checkStability() is asked first: refused cases are reported, and run anyway to show the
// refusal is needed (the table's last column).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "../test_fluid_support.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/grid_pressure.hpp"
#include "liqcrit/sim/fluid/stability.hpp"

namespace liqcrit::sim::fluid {
namespace {

struct Outcome {
  bool finite = true;
  double energyRatio = 0.0;  // max E(t) / E(0)
  double maxPressure = 0.0;
};

constexpr double kDensity = 2650.0, kSigmaN = 2.4e6, kStiffnessNumber = 1e3;

Outcome runCoupled(const FluidOptions& o, double dt, int steps) {
  FluidGrid g;
  g.nx = 8;
  g.nz = 5;
  g.lx = 0.032;
  g.zBottom = 0.0;
  g.zTop = 0.020;
  test::TestGrains grains = test::jitteredPacking(91, g.lx, g.zBottom, g.zTop, 2.1e-3, 1e-3, 0.3);
  const std::size_t n = grains.x.size();
  const std::vector<double> x0 = grains.x, z0 = grains.z;
  std::vector<double> mass(n), ax(n, 0.0), az(n, 0.0);
  const double kn = kStiffnessNumber * kSigmaN;  // N/m per metre
  Rng rng(92);
  for (std::size_t p = 0; p < n; ++p) {
    mass[p] = kDensity * std::numbers::pi * grains.r[p] * grains.r[p];
    grains.vx[p] = 0.05 * rng.normal();
    grains.vz[p] = 0.05 * rng.normal();
  }
  GridPressureModel model(o, g);
  const WallsState walls{g.zBottom, g.zTop, 0.0, 0.0};
  model.deposit(grains.view(), walls);
  const auto energy = [&]() {
    double e = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
      const double dx = grains.x[p] - x0[p], dz = grains.z[p] - z0[p];
      e += 0.5 * mass[p] * (grains.vx[p] * grains.vx[p] + grains.vz[p] * grains.vz[p]) +
           0.5 * kn * (dx * dx + dz * dz);
    }
    const auto& s = model.storage();
    for (std::size_t c = 0; c < s.size() && c < model.pressure().size(); ++c)
      e += 0.5 * s[c] * g.cellArea() * model.pressure()[c] * model.pressure()[c];
    return e;
  };
  const double e0 = energy();
  Outcome out;
  for (int step = 0; step < steps; ++step) {
    // Half kick + drift.
    for (std::size_t p = 0; p < n; ++p) {
      grains.vx[p] += 0.5 * dt * ax[p];
      grains.vz[p] += 0.5 * dt * az[p];
      grains.x[p] += dt * grains.vx[p];
      grains.z[p] += dt * grains.vz[p];
    }
    // Fluid step with positions at t + dt and half-step velocities (as the world's hook).
    model.advance(grains.view(), walls, dt);
    GrainForcesOut f = grains.forces();
    model.addGrainForces(grains.view(), f);
    for (std::size_t p = 0; p < n; ++p) {
      ax[p] = (grains.fx[p] - kn * (grains.x[p] - x0[p])) / mass[p];
      az[p] = (grains.fz[p] - kn * (grains.z[p] - z0[p])) / mass[p];
      grains.vx[p] += 0.5 * dt * ax[p];
      grains.vz[p] += 0.5 * dt * az[p];
    }
    const double e = energy();
    if (!std::isfinite(e)) {
      out.finite = false;
      break;
    }
    out.energyRatio = std::max(out.energyRatio, e / e0);
    out.maxPressure = std::max(out.maxPressure, std::abs(model.maxPressure()));
    if (out.energyRatio > 1e6) break;  // blown up, no need to go on
  }
  return out;
}

TEST(FluidValidationStability, StressTable) {
  const double massMin = kDensity * std::numbers::pi * 0.8e-3 * 0.8e-3;
  const double demLimit = std::sqrt(massMin / (kStiffnessNumber * kSigmaN));
  std::printf("\nDEM limit sqrt(m_min / k_n) = %.3e s (k_n = %.2e N/m per m)\n\n", demLimit,
              kStiffnessNumber * kSigmaN);
  std::printf(
      "| boundary | k (m^2) | beta (1/Pa) | dt (s) | check | finite | max E/E0 | "
      "max P (Pa) | verdict |\n|---|---|---|---|---|---|---|---|---|\n");
  int accepted = 0, acceptedStable = 0, refused = 0, refusedUnstable = 0;
  for (const FluidBoundary b : {FluidBoundary::kDrained, FluidBoundary::kUndrained}) {
    for (const double k : {1e-18, 1e-14, 1e-10, 1e-6}) {
      for (const double beta : {1e-12, 1e-10, 4.5e-10, 1e-7}) {
        for (const double dt : {1e-8, 1e-7, demLimit}) {
          FluidOptions o;
          o.bottom = o.top = b;
          o.compressibility = beta;
          o.permeability.model = PermeabilityModel::kImposed;
          o.permeability.imposed = k;
          o.permeability.maximum = 1e-5;
          CouplingCheck c;
          c.dt = dt;
          c.minGrainMass = massMin;
          c.minGrainRadius = 0.8e-3;
          c.cellSize = 4e-3;
          bool ok = true;
          try {
            checkStability(o, c);
          } catch (const InputError&) {
            ok = false;
          }
          const Outcome r = runCoupled(o, dt, 1500);
          const bool stable = r.finite && r.energyRatio < 2.0;
          if (ok) {
            ++accepted;
            acceptedStable += stable;
          } else {
            ++refused;
            refusedUnstable += !stable;
          }
          std::printf("| %s | %.0e | %.1e | %.2e | %s | %s | %.3g | %.3g | %s |\n",
                      toString(b).c_str(), k, beta, dt, ok ? "accepted" : "refused",
                      r.finite ? "yes" : "NO", r.energyRatio, r.maxPressure,
                      stable ? "stable" : "UNSTABLE");
          if (ok) {
            EXPECT_TRUE(stable) << "k " << k << " beta " << beta << " dt " << dt;
          }
        }
      }
    }
  }
  std::printf("\naccepted %d (stable %d), refused %d (unstable when run anyway %d)\n", accepted,
              acceptedStable, refused, refusedUnstable);
  // Out-of-range inputs are refused before any run, with the key in the message.
  FluidOptions bad;
  bad.compressibility = 1e-14;
  EXPECT_THROW(bad.validate(), InputError);
  bad = FluidOptions{};
  bad.permeability.model = PermeabilityModel::kImposed;
  bad.permeability.imposed = 1e-4;
  EXPECT_THROW(bad.validate(), InputError);
}

}  // namespace
}  // namespace liqcrit::sim::fluid
