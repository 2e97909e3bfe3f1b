// The one-shot `liqcrit analyze` against the library's warm search (issue 25; docs/surfaces.md,
// "One-shot analyze"). Never a test: tests/bench/analyze_oneshot.sh runs it.
//
//   bench_analyze map PATH N [SEED]    writes an N x N periodic noise map (uniform in [0, 3 MPa),
//                                      float64, sigma_n = 2.4 MPa) as CF netCDF-4 with the
//                                      tests' map writer: the input of the process timings
//   bench_analyze phases PATH [K]      one cold pass of what analyze does with PATH, each phase
//                                      timed once (thread CPU time) (run it as a fresh process:
//                                      first touch and all, as the command pays it); CSV on stdout
//   bench_analyze atlas DATASETS       run time against error on the shipped maps
//   (docs/surfaces.md,
//                                      "Run time against error"): exact search against --decide
//                                      and the slope K on every frame, and the map size (the maps
//                                      refined by interpolation, 2D to 768 x 2240, 3D to 64 x 48 x
//                                      64) at a fixed 45 degree slope; CSV on stdout
//   bench_analyze [--benchmark_*]      Google Benchmark: the warm search (one GraphSurfaceSearch2D
//                                      reused), a cold one (new search each call), the default
//                                      criteria warm, and one frame read, on the same map as `map`
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "liqcrit/analysis/analysis.hpp"
#include "liqcrit/criteria.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/surface.hpp"
#include "liqcrit/surface3d.hpp"
#include "map_writer.hpp"

using namespace liqcrit;

namespace {

constexpr double kSigmaN = 2.4e6;  // Pa
constexpr std::uint64_t kSeed = 20261221;

std::vector<double> noise(std::size_t cells, std::uint64_t seed) {
  Rng rng(seed, 1);
  std::vector<double> v(cells);
  for (double& x : v) x = 3e6 * rng.uniform();
  return v;
}

Grid mapGrid(std::size_t n) {
  Grid g = Grid::uniform2D(n, n, 0.002, 0.002);
  g.x.periodic = true;
  return g;
}

int writeMap(const std::string& path, std::size_t n, std::uint64_t seed) {
  const Grid g = mapGrid(n);
  const std::vector<double> v = noise(g.cells(), seed);
  test::MapWriteOptions o;
  o.sigmaN = kSigmaN;
  o.title = "noise map for bench_analyze";
  o.attributes = {{"periodic", "yes"}};
  test::MapSeriesWriter w(path, g, o);
  w.append(FieldView{&g, v.data()}, 0.0);
  w.close();
  return 0;
}

// CPU time of this thread (user + system, page faults included), in ms: on a shared machine
// the wall time of one cold pass mostly measures the other processes.
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
  }
};
double msSince(double t0) {
  return Clock::now() - t0;
}
// Minor page faults so far: on a virtual machine each first touch of a page costs several us,
// the largest single cost of a one-shot run on a large map.
long faults() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}
long faultsSince(long& f0) {
  const long f = faults(), d = f - f0;
  f0 = f;
  return d;
}

// What analyzeFile does for one frame, each step timed once, cold.
int phases(const std::string& path, int slope) {
  std::printf("phase,ms,page_faults\n");
  long f0 = faults();
  auto t = Clock::now();
  std::unique_ptr<io::FrameSource> src = io::openFrames(path);
  std::printf("open,%.3f,%ld\n", msSince(t), faultsSince(f0));
  const Grid& grid = src->grid();
  t = Clock::now();
  CriteriaOptions co;
  co.surface.slope = slope;
  std::vector<std::unique_ptr<Criterion>> all = makeCriteria(selectCriteria("", 2), grid, co);
  std::printf("make_criteria,%.3f,%ld\n", msSince(t), faultsSince(f0));
  t = Clock::now();
  Frame frame = src->read(0);
  std::printf("read,%.3f,%ld\n", msSince(t), faultsSince(f0));
  const FieldView view = frame.view(grid);
  t = Clock::now();
  checkFieldLimits(view);
  std::printf("check_limits,%.3f,%ld\n", msSince(t), faultsSince(f0));
  double sink = 0.0;
  for (auto& c : all) {
    t = Clock::now();
    sink += c->evaluate(view, CriterionContext{kSigmaN, kDefaultTolerance}).best;
    std::printf("%s,%.3f,%ld\n", c->name().c_str(), msSince(t), faultsSince(f0));
  }
  // The same search again in the same process: warm (buffers and pages reused).
  for (auto& c : all) {
    if (c->name() != "surface") continue;
    t = Clock::now();
    sink += c->evaluate(view, CriterionContext{kSigmaN, kDefaultTolerance}).best;
    std::printf("surface_again,%.3f,%ld\n", msSince(t), faultsSince(f0));
  }
  return sink == 0.123 ? 1 : 0;
}

// --- the work-precision atlas of the searches ---------------------------------------------------

// Wall time of f, the minimum over `reps` calls (the usual filter on a shared machine), in s.
template <class F>
double minSeconds(F&& f, int reps) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

// The frame refined r times along every axis: cell-centred (bi/tri)linear interpolation, periodic
// along x (and y), clamped at the bottom and top; a masked corner makes the fine cell masked.
std::vector<double> refine(const Grid& g, const double* v, std::size_t r, Grid& fine) {
  const bool three = g.rank() == 3;
  const std::size_t nz = g.nz(), ny = g.ny(), nx = g.nx();
  const double rd = static_cast<double>(r);
  const double dz = g.z.spacing() / rd, dx = g.x.spacing() / rd;
  fine = three ? Grid::uniform3D(nz * r, ny * r, nx * r, dz, g.y.spacing() / rd, dx)
               : Grid::uniform2D(nz * r, nx * r, dz, dx);
  fine.x.periodic = g.x.periodic;
  if (three) fine.y.periodic = g.y.periodic;
  // Fine centre m sits at coarse index (m + 0.5) / r - 0.5.
  auto split = [&](std::size_t m, std::size_t n, bool periodic, std::size_t& a, std::size_t& b,
                   double& w) {
    double u = (static_cast<double>(m) + 0.5) / static_cast<double>(r) - 0.5;
    if (!periodic) u = std::min(std::max(u, 0.0), static_cast<double>(n - 1));
    const double fl = std::floor(u);
    w = u - fl;
    const auto base = static_cast<long>(fl);
    const auto wrap = [&](long i) {
      const long nn = static_cast<long>(n);
      return static_cast<std::size_t>(((i % nn) + nn) % nn);
    };
    a = periodic ? wrap(base) : static_cast<std::size_t>(base);
    b = periodic ? wrap(base + 1) : std::min(a + 1, n - 1);
  };
  std::vector<double> out(fine.cells());
  const std::size_t fy = three ? ny * r : 1;
  for (std::size_t k = 0; k < nz * r; ++k) {
    std::size_t k0, k1;
    double wk;
    split(k, nz, false, k0, k1, wk);
    for (std::size_t j = 0; j < fy; ++j) {
      std::size_t j0 = 0, j1 = 0;
      double wj = 0.0;
      if (three) split(j, ny, g.y.periodic, j0, j1, wj);
      for (std::size_t i = 0; i < nx * r; ++i) {
        std::size_t i0, i1;
        double wi;
        split(i, nx, g.x.periodic, i0, i1, wi);
        const auto at = [&](std::size_t kk, std::size_t jj, std::size_t ii) {
          return v[(kk * ny + jj) * nx + ii];
        };
        const auto plane = [&](std::size_t jj) {
          const double lo = (1 - wi) * at(k0, jj, i0) + wi * at(k0, jj, i1);
          const double hi = (1 - wi) * at(k1, jj, i0) + wi * at(k1, jj, i1);
          return (1 - wk) * lo + wk * hi;
        };
        out[fine.index(k, j, i)] = three ? (1 - wj) * plane(j0) + wj * plane(j1) : plane(0);
      }
    }
  }
  return out;
}

struct Run {
  double seconds = 0.0;
  SurfaceResult result;
};

Run exact(const FieldView& f, const SurfaceOptions& o, int reps) {
  Run r;
  if (f.grid->rank() == 2) {
    GraphSurfaceSearch2D search(o);  // warm after the first call: the minimum is the warm time
    r.seconds = minSeconds([&] { r.result = search.run(f); }, reps);
  } else {
    r.seconds = minSeconds([&] { r.result = searchSurface3D(f, o); }, reps);
  }
  return r;
}

Decision decision(const FieldView& f, double level, const SurfaceOptions& o) {
  return f.grid->rank() == 2 ? decide(f, level, o) : decide3D(f, level, o);
}

int atlas(const std::string& datasets) {
  const double level = liquefactionLevel(kSigmaN, kDefaultTolerance);
  // 1. Exact against --decide and the slope K, every frame of the shipped maps.
  std::printf(
      "suite,map,K,frames,exact_ms_per_frame,decide_ms_per_frame,decided_by_bounds,"
      "mean_gap_over_sigma_n,max_gap_over_sigma_n,verdicts_agree,mean_best_over_sigma_n,"
      "mean_change_from_K_minus_1_over_sigma_n\n");
  for (const std::string name : {"band_series.nc", "band_3d.nc"}) {
    std::unique_ptr<io::FrameSource> src = io::openFrames(datasets + "/maps/" + name);
    std::vector<Frame> frames;
    for (std::size_t k = 0; k < src->frameCount(); ++k) frames.push_back(src->read(k));
    const Grid& g = src->grid();
    const int kmax = g.rank() == 2 ? 6 : 3;
    std::vector<double> previous(frames.size(), kMissing);
    for (int K = 0; K <= kmax; ++K) {
      SurfaceOptions o;
      o.slope = K;
      const int reps = g.rank() == 2 ? 20 : 5;
      double te = 0.0, td = 0.0, gapSum = 0.0, gapMax = 0.0, bestSum = 0.0, changeSum = 0.0;
      int byBounds = 0, agree = 0;
      for (std::size_t k = 0; k < frames.size(); ++k) {
        const FieldView f = frames[k].view(g);
        const Run e = exact(f, o, reps);
        te += e.seconds;
        Decision d;
        td += minSeconds([&] { d = decision(f, level, o); }, reps);
        agree += d.liquefied == (e.result.average >= level) ? 1 : 0;
        if (d.certificate != "exact-search") {
          ++byBounds;
          const double gap = (d.upperBound - d.lowerBound) / kSigmaN;
          gapSum += gap;
          gapMax = std::max(gapMax, gap);
        }
        bestSum += e.result.average / kSigmaN;
        if (!isMissing(previous[k])) changeSum += (e.result.average - previous[k]) / kSigmaN;
        previous[k] = e.result.average;
      }
      const double n = static_cast<double>(frames.size());
      std::printf("k,%s,%d,%zu,%.4g,%.4g,%d,%.3g,%.3g,%d,%.5f,%s\n", name.c_str(), K, frames.size(),
                  1e3 * te / n, 1e3 * td / n, byBounds, byBounds ? gapSum / byBounds : 0.0, gapMax,
                  agree, bestSum / n, K == 0 ? "" : std::to_string(changeSum / n).c_str());
      std::fflush(stdout);
    }
  }
  // 2. Map size at a fixed physical slope (45 degrees, dx = dz: K = 1 at every size): the maps
  // refined r times; the change of the optimum against the finest grid, the bounds' gap.
  std::printf(
      "suite,map,frame,r,shape,cells,K,exact_s,decide_s,certificate,best_over_sigma_n,"
      "change_vs_finest_over_sigma_n,gap_over_sigma_n\n");
  struct Case {
    std::string map;
    std::size_t frame;
    std::vector<std::size_t> factors;
  };
  for (const Case& c :
       {Case{"band_series.nc", 50, {1, 2, 4, 8, 16, 32, 64}},
        Case{"band_series.nc", 30, {1, 2, 4, 8, 16, 32, 64}}, Case{"band_3d.nc", 0, {1, 2, 4}}}) {
    std::unique_ptr<io::FrameSource> src = io::openFrames(datasets + "/maps/" + c.map);
    const Frame coarse = src->read(c.frame);
    struct Row {
      std::size_t r;
      std::string shape;
      std::size_t cells;
      int K;
      double te, td;
      std::string certificate;
      double best, gap;
    };
    std::vector<Row> rows;
    for (const std::size_t r : c.factors) {
      Grid fine;
      const std::vector<double> v = refine(src->grid(), coarse.values.data(), r, fine);
      const FieldView f{&fine, v.data()};
      SurfaceOptions o;
      o.maxAngleDeg = 45.0;
      const int reps = fine.cells() > 200000 ? 5 : 9;
      const Run e = exact(f, o, fine.rank() == 3 && r > 2 ? 3 : reps);
      Decision d;
      const double td =
          minSeconds([&] { d = decision(f, level, o); }, fine.rank() == 3 && r > 2 ? 3 : reps);
      std::string shape = std::to_string(fine.nz()) + "x" +
                          (fine.rank() == 3 ? std::to_string(fine.ny()) + "x" : "") +
                          std::to_string(fine.nx());
      rows.push_back(
          {r, shape, fine.cells(), e.result.slope, e.seconds, td, d.certificate,
           e.result.average / kSigmaN,
           d.certificate == "exact-search" ? 0.0 : (d.upperBound - d.lowerBound) / kSigmaN});
    }
    for (const Row& w : rows)
      std::printf("size,%s,%zu,%zu,%s,%zu,%d,%.4g,%.4g,%s,%.6f,%.2e,%.3g\n", c.map.c_str(), c.frame,
                  w.r, w.shape.c_str(), w.cells, w.K, w.te, w.td, w.certificate.c_str(), w.best,
                  std::abs(w.best - rows.back().best), w.gap);
    std::fflush(stdout);
  }
  return 0;
}

// Google Benchmark cases, on the map `map` writes (the same generator and seed).
struct Map {
  Grid grid;
  std::vector<double> values;
  explicit Map(std::size_t n) : grid(mapGrid(n)), values(noise(grid.cells(), kSeed)) {}
  FieldView view() const { return FieldView{&grid, values.data()}; }
};

void BM_SurfaceWarm(benchmark::State& state) {
  const Map m(static_cast<std::size_t>(state.range(0)));
  SurfaceOptions o;
  o.slope = static_cast<int>(state.range(1));
  GraphSurfaceSearch2D search(o);
  for (auto _ : state) benchmark::DoNotOptimize(search.run(m.view()).average);
}
BENCHMARK(BM_SurfaceWarm)
    ->Args({1024, 1})
    ->Args({1024, 2})
    ->Args({1024, 4})
    ->Args({256, 1})
    ->Unit(benchmark::kMillisecond);

void BM_SurfaceCold(benchmark::State& state) {
  const Map m(static_cast<std::size_t>(state.range(0)));
  SurfaceOptions o;
  o.slope = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(searchSurface2D(m.view(), o).average);
}
BENCHMARK(BM_SurfaceCold)->Args({1024, 1})->Unit(benchmark::kMillisecond);

void BM_SurfaceCriterionWarm(benchmark::State& state) {
  const Map m(static_cast<std::size_t>(state.range(0)));
  CriteriaOptions co;
  std::vector<std::unique_ptr<Criterion>> c = makeCriteria({"surface"}, m.grid, co);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        c[0]->evaluate(m.view(), CriterionContext{kSigmaN, kDefaultTolerance}).best);
}
BENCHMARK(BM_SurfaceCriterionWarm)->Arg(1024)->Unit(benchmark::kMillisecond);

void BM_DefaultCriteriaWarm(benchmark::State& state) {
  const Map m(static_cast<std::size_t>(state.range(0)));
  CriteriaOptions co;
  std::vector<std::unique_ptr<Criterion>> c = makeCriteria(selectCriteria("", 2), m.grid, co);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        evaluateCriteria(c, m.view(), CriterionContext{kSigmaN, kDefaultTolerance}).size());
}
BENCHMARK(BM_DefaultCriteriaWarm)->Arg(1024)->Unit(benchmark::kMillisecond);

void BM_ReadFrame(benchmark::State& state) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "liqcrit_bench_analyze_read.nc").string();
  writeMap(path, static_cast<std::size_t>(state.range(0)), kSeed);
  std::unique_ptr<io::FrameSource> src = io::openFrames(path);
  for (auto _ : state) benchmark::DoNotOptimize(src->read(0).values.data());
  std::filesystem::remove(path);
}
BENCHMARK(BM_ReadFrame)->Arg(1024)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "map" && argc >= 4)
    return writeMap(argv[2], std::strtoul(argv[3], nullptr, 10),
                    argc > 4 ? std::strtoull(argv[4], nullptr, 10) : kSeed);
  if (what == "atlas" && argc >= 3) return atlas(argv[2]);
  if (what == "phases" && argc >= 3) return phases(argv[2], argc > 3 ? std::atoi(argv[3]) : 1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
