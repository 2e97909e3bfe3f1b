// Per-step kernels of the grid pore-fluid model on the paper's layer (1680 grains of about
// 1 mm, 35 x 12 cells of 2 mm), each beside its slow reference, for ratios measured in one run:
//
//   build/release/tests/bench/bench_fluid_kernels --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true        (one command line)
//
// Deposit: the padded batch kernel (solid_deposit.cpp) vs the scalar per-grain kernel with the
// wall fold (tent_kernel.hpp). Forces: the padded interpolation from kept stencils vs the scalar
// kernel per grain. Jacobi: the drained layer's pressure step vs Eigen's SimplicialLDLT of the
// same matrix, refactorised (the reference) and with its factorisation reused, and the
// vectorised sweeps vs the same sweeps cell by cell (solveReference; reference:1).
#include <benchmark/benchmark.h>

#include <Eigen/SparseCholesky>
#include <numbers>
#include <vector>

#include "liqcrit/rng.hpp"
#include "liqcrit/sim/fluid/darcy_flux.hpp"
#include "liqcrit/sim/fluid/fluid_force.hpp"
#include "liqcrit/sim/fluid/jacobi_pressure.hpp"
#include "liqcrit/sim/fluid/pressure_step.hpp"
#include "liqcrit/sim/fluid/solid_fields.hpp"
#include "liqcrit/sim/fluid/tent_kernel.hpp"

namespace {

using namespace liqcrit::sim;
using namespace liqcrit::sim::fluid;

struct Layer {
  FluidGrid grid;
  std::vector<double> x, z, r, vx, vz, fx, fz;
  GrainsView view() const { return {x.size(), x.data(), z.data(), r.data(), vx.data(), vz.data()}; }
};

// A jittered lattice in the order the DEM keeps its grains (sorted by rows of cells).
Layer paperLayer() {
  Layer l;
  l.grid.nx = 35;
  l.grid.nz = 12;
  l.grid.lx = 0.07;
  l.grid.zBottom = 0.0;
  l.grid.zTop = 0.024;
  liqcrit::Rng rng(2026, 5);
  for (int k = 0; k < 24; ++k) {
    for (int i = 0; i < 70; ++i) {
      l.x.push_back((i + 0.5 + 0.4 * (rng.uniform() - 0.5)) * 1e-3);
      l.z.push_back((k + 0.5 + 0.4 * (rng.uniform() - 0.5)) * 1e-3);
      l.r.push_back(0.5e-3 * (0.8 + 0.4 * rng.uniform()));
      l.vx.push_back(rng.normal());
      l.vz.push_back(0.01 * rng.normal());
    }
  }
  l.fx.assign(l.x.size(), 0.0);
  l.fz.assign(l.x.size(), 0.0);
  return l;
}

void BM_DepositPadded(benchmark::State& state) {
  const Layer l = paperLayer();
  SolidFields out;
  StencilArrays stencils;
  for (auto _ : state) {
    depositSolid(l.grid, l.view(), out, &stencils);
    benchmark::DoNotOptimize(out.solidFraction.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(l.x.size()));
}
BENCHMARK(BM_DepositPadded);

// Its two halves: the stencils and areas, and the accumulation from kept stencils.
void BM_DepositStencilsOnly(benchmark::State& state) {
  const Layer l = paperLayer();
  StencilArrays stencils;
  const TentKernel kernel(l.grid);
  for (auto _ : state) {
    kernel(l.x.size(), l.x.data(), l.z.data(), stencils);
    grainAreas(l.grid, l.view(), stencils.area.data());
    benchmark::DoNotOptimize(stencils.base.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(l.x.size()));
}
BENCHMARK(BM_DepositStencilsOnly);

void BM_DepositFromStencils(benchmark::State& state) {
  const Layer l = paperLayer();
  SolidFields out;
  StencilArrays stencils;
  depositSolid(l.grid, l.view(), out, &stencils);
  for (auto _ : state) {
    depositSolid(l.grid, l.view(), stencils, out);
    benchmark::DoNotOptimize(out.solidFraction.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(l.x.size()));
}
BENCHMARK(BM_DepositFromStencils);

// The obvious sum with the scalar kernel (the tests' reference).
void BM_DepositScalarReference(benchmark::State& state) {
  const Layer l = paperLayer();
  const std::size_t n = l.grid.cells();
  std::vector<double> wv(n), wvx(n), wvz(n);
  for (auto _ : state) {
    std::fill(wv.begin(), wv.end(), 0.0);
    std::fill(wvx.begin(), wvx.end(), 0.0);
    std::fill(wvz.begin(), wvz.end(), 0.0);
    const TentKernel kernel(l.grid);
    for (std::size_t p = 0; p < l.x.size(); ++p) {
      const TentStencil t = kernel(l.x[p], l.z[p]);
      const double v = std::numbers::pi * l.r[p] * l.r[p];
      for (int j = 0; j < 4; ++j) {
        wv[t.cell[j]] += t.weight[j] * v;
        wvx[t.cell[j]] += t.weight[j] * v * l.vx[p];
        wvz[t.cell[j]] += t.weight[j] * v * l.vz[p];
      }
    }
    benchmark::DoNotOptimize(wv.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(l.x.size()));
}
BENCHMARK(BM_DepositScalarReference);

void BM_ForcesPadded(benchmark::State& state) {
  Layer l = paperLayer();
  SolidFields solid;
  StencilArrays stencils;
  depositSolid(l.grid, l.view(), solid, &stencils);
  std::vector<double> p(l.grid.cells()), gx, gz, scaled;
  for (std::size_t c = 0; c < p.size(); ++c) p[c] = 1e5 * std::sin(0.37 * static_cast<double>(c));
  computePressureGradient(l.grid, p, gx, gz);
  scaledPressureGradient(l.grid, gx, gz, solid.solidFraction, scaled);
  for (auto _ : state) {
    addFluidForcesRange(l.grid, scaled, stencils, 0, l.x.size(),
                        GrainForcesOut{l.fx.data(), l.fz.data()});
    benchmark::DoNotOptimize(l.fx.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(l.x.size()));
}
BENCHMARK(BM_ForcesPadded);

void BM_ForcesScalarReference(benchmark::State& state) {
  Layer l = paperLayer();
  SolidFields solid;
  depositSolid(l.grid, l.view(), solid);
  std::vector<double> p(l.grid.cells()), gx, gz;
  for (std::size_t c = 0; c < p.size(); ++c) p[c] = 1e5 * std::sin(0.37 * static_cast<double>(c));
  computePressureGradient(l.grid, p, gx, gz);
  for (auto _ : state) {
    const TentKernel kernel(l.grid);
    for (std::size_t q = 0; q < l.x.size(); ++q) {
      const TentStencil t = kernel(l.x[q], l.z[q]);
      double sx = 0.0, sz = 0.0;
      for (int j = 0; j < 4; ++j) {
        sx += t.weight[j] * gx[t.cell[j]] / solid.solidFraction[t.cell[j]];
        sz += t.weight[j] * gz[t.cell[j]] / solid.solidFraction[t.cell[j]];
      }
      const double v = std::numbers::pi * l.r[q] * l.r[q];
      l.fx[q] -= v * sx;
      l.fz[q] -= v * sz;
    }
    benchmark::DoNotOptimize(l.fx.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(l.x.size()));
}
BENCHMARK(BM_ForcesScalarReference);

// The drained scene's pressure step: k = 1e-14 m^2, beta Phi = 4.5e-10 x 0.36, dt = 2.26e-7 s.
struct DrainedStep {
  Layer l = paperLayer();
  FaceTransmissibilities faces;
  std::vector<double> storage, diagonal, rhs, pressure;
  DrainedStep() {
    const std::size_t n = l.grid.cells();
    const std::vector<double> k(n, 1e-14);
    computeTransmissibilities(l.grid, k, 1e-3, true, true, faces);
    storage.assign(n, 4.5e-10 * 0.36);
    diagonal.resize(n);
    const double dt = 2.26e-7;
    for (std::size_t c = 0; c < n; ++c) diagonal[c] = storage[c] * l.grid.cellArea() / dt;
    pressure.resize(n);
    rhs.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
      pressure[c] = 1e6 * std::sin(0.37 * static_cast<double>(c));
      rhs[c] = diagonal[c] * pressure[c] + 1e-9 * std::cos(0.11 * static_cast<double>(c));
    }
  }
};

// reference:0 the vectorised sweeps, reference:1 the same sweeps cell by cell (its reference,
// the same bits).
void BM_PressureJacobi(benchmark::State& state) {
  DrainedStep d;
  JacobiPressureSolver jacobi;
  jacobi.setup(d.l.grid, d.diagonal, d.faces);
  const bool reference = state.range(0) != 0;
  std::vector<double> x;
  for (auto _ : state) {
    x = d.pressure;  // warm start P^n
    benchmark::DoNotOptimize(reference ? jacobi.solveReference(d.rhs.data(), x.data(), 1e-13)
                                       : jacobi.solve(d.rhs.data(), x.data(), 1e-13));
  }
}
BENCHMARK(BM_PressureJacobi)->Arg(0)->Arg(1)->ArgName("reference");

void BM_PressureLdltReference(benchmark::State& state) {
  DrainedStep d;
  PressureSystem system;
  const WallPressures walls{true, true, 0.0, 0.0};
  const std::vector<double> zero(d.l.grid.cells(), 0.0);
  const double dt = 2.26e-7;
  system.assemble(d.l.grid, d.storage, d.faces, zero, walls, dt, d.pressure);
  const bool reuse = state.range(0) != 0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  ldlt.compute(system.matrix());
  for (auto _ : state) {
    if (!reuse) ldlt.compute(system.matrix());
    Eigen::VectorXd x = ldlt.solve(system.rhs());
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_PressureLdltReference)->Arg(0)->Arg(1)->ArgName("reuse");

}  // namespace

BENCHMARK_MAIN();
