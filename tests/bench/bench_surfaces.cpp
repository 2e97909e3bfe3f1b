// Surface-search benchmarks; CSV on stdout. Timings are the minimum over repetitions (at least
// 3, or as many as fit in ~0.3 s), one thread, on the machine named in the CSV comment line.
//
//   bench_surfaces 2d [maxN]        2D maps N x N (64..maxN), K = 1..4: fast vs per-start reference
//   bench_surfaces frames [count]   paper-size frames (Nz = 12, Nx = 35), K = 1: frames per second
//   bench_surfaces 3d N NZ BACKEND [plain]   one 3D solve (BACKEND native|lemon|bk|pr); peak RSS
//   bench_surfaces refine           smooth map at a fixed 45 degree slope, h = 1/16 .. 1/2048
//   bench_surfaces dump N K FILE    writes an N x N noise map (float64, [z][x]) and prints our
//                                   exact periodic optimum (for the scikit-image comparison)
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "liqcrit/rng.hpp"
#include "liqcrit/surface.hpp"
#include "liqcrit/surface3d.hpp"

using namespace liqcrit;

namespace {

double seconds(const std::function<void()>& f, double budget = 0.3, int minReps = 3) {
  double best = 1e300, total = 0.0;
  for (int rep = 0; rep < minReps || total < budget; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, dt);
    total += dt;
    if (rep > 1000) break;
  }
  return best;
}

std::vector<double> noise(std::size_t n, std::uint64_t seed) {
  Rng rng(seed, 1);
  std::vector<double> v(n);
  for (auto& x : v) x = rng.uniform();
  return v;
}

long peakRssKiB() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

int bench2D(std::size_t maxN) {
  std::printf("suite,nz,nx,K,fast_s,fast_cells_per_s,reference_s,reference_over_fast,average\n");
  for (std::size_t n = 64; n <= maxN; n *= 2) {
    Grid g = Grid::uniform2D(n, n, 1.0, 1.0);
    const std::vector<double> v = noise(g.cells(), n);
    const FieldView f{&g, v.data()};
    for (int k = 1; k <= 4; ++k) {
      SurfaceOptions o;
      o.slope = k;
      GraphSurfaceSearch2D search(o);
      double avg = 0.0;
      const double tf = seconds([&] { avg = search.run(f).average; });
      double tr = NAN;
      if (n <= 1024) {
        double ar = 0.0;
        tr = seconds([&] { ar = searchSurface2DReference(f, o).average; }, 0.0, 1);
        if (ar != avg) std::fprintf(stderr, "MISMATCH n=%zu K=%d %.17g %.17g\n", n, k, avg, ar);
      }
      std::printf("2d,%zu,%zu,%d,%.6g,%.4g,%.6g,%.4g,%.12g\n", n, n, k, tf,
                  static_cast<double>(g.cells()) / tf, tr, tr / tf, avg);
      std::fflush(stdout);
    }
  }
  return 0;
}

int benchFrames(std::size_t count) {
  std::printf("suite,nz,nx,K,frames,total_s,frames_per_s,reference_frames_per_s\n");
  Grid g = Grid::uniform2D(12, 35, 1.0, 1.0);
  std::vector<std::vector<double>> frames;
  for (std::size_t i = 0; i < count; ++i) frames.push_back(noise(g.cells(), 1000 + i));
  for (int k = 1; k <= 2; ++k) {
    SurfaceOptions o;
    o.slope = k;
    GraphSurfaceSearch2D search(o);
    double sink = 0.0;
    const double t = seconds(
        [&] {
          for (const auto& fr : frames) sink += search.run(FieldView{&g, fr.data()}).average;
        },
        0.0, 3);
    const double tr = seconds(
        [&] {
          for (const auto& fr : frames)
            sink += searchSurface2DReference(FieldView{&g, fr.data()}, o).average;
        },
        0.0, 1);
    std::printf("frames,12,35,%d,%zu,%.6g,%.4g,%.4g\n", k, count, t, static_cast<double>(count) / t,
                static_cast<double>(count) / tr);
    if (sink == 0.12345) std::printf("#\n");
  }
  return 0;
}

int bench3D(std::size_t n, std::size_t nz, const std::string& backend, bool plain) {
  Grid g = Grid::uniform3D(nz, n, n, 1.0, 1.0, 1.0);
  const std::vector<double> v = noise(g.cells(), 7);
  SurfaceOptions o;
  o.slope = 1;
  MinCutOptions m;
  m.columnPreflow = !plain;
  if (backend == "native")
    m.backend = MaxFlowBackend::kNative;
  else if (backend == "lemon")
    m.backend = MaxFlowBackend::kLemonPreflow;
  else if (backend == "bk")
    m.backend = MaxFlowBackend::kBoostBoykovKolmogorov;
  else if (backend == "pr")
    m.backend = MaxFlowBackend::kBoostPushRelabel;
  else
    return 2;
  MinCutStats st;
  SurfaceResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r = searchSurface3D(FieldView{&g, v.data()}, o, m, &st);
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("3d,%zu,%zu,%zu,%s,%s,%.4g,%.4g,%zu,%zu,%.1f,%.12g\n", nz, n, n, backend.c_str(),
              plain ? "plain" : "column-preflow", t, static_cast<double>(g.cells()) / t, st.nodes,
              st.arcs, static_cast<double>(peakRssKiB()) / 1024.0, r.average);
  return 0;
}

// Smooth periodic map on [0,1]^2: a sinuous ridge plus a gentle tilt; slope fixed at 45 deg.
int benchRefine() {
  std::printf("suite,N,h,K,average,abs_change_vs_finest,time_s\n");
  std::vector<std::size_t> ns{16, 32, 64, 128, 256, 512, 1024, 2048};
  std::vector<double> avg, times;
  for (std::size_t n : ns) {
    const double h = 1.0 / static_cast<double>(n);
    Grid g = Grid::uniform2D(n, n, h, h);
    std::vector<double> v(g.cells());
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        const double x = (static_cast<double>(i) + 0.5) * h, z = (static_cast<double>(k) + 0.5) * h;
        const double zc = 0.5 + 0.15 * std::sin(2 * M_PI * x) + 0.05 * std::sin(6 * M_PI * x);
        v[k * n + i] = std::exp(-std::pow((z - zc) / 0.08, 2)) + 0.2 * z * std::cos(2 * M_PI * x);
      }
    }
    SurfaceOptions o;
    o.maxAngleDeg = 45.0;
    GraphSurfaceSearch2D s(o);
    double a = 0.0;
    times.push_back(seconds([&] { a = s.run(FieldView{&g, v.data()}).average; }));
    avg.push_back(a);
  }
  for (std::size_t i = 0; i < ns.size(); ++i)
    std::printf("refine,%zu,%.6g,1,%.12g,%.3g,%.4g\n", ns[i], 1.0 / static_cast<double>(ns[i]),
                avg[i], std::abs(avg[i] - avg.back()), times[i]);
  return 0;
}

int dump(std::size_t n, int k, const char* file) {
  Grid g = Grid::uniform2D(n, n, 1.0, 1.0);
  const std::vector<double> v = noise(g.cells(), n);
  FILE* out = std::fopen(file, "wb");
  if (!out) return 1;
  std::fwrite(v.data(), sizeof(double), v.size(), out);
  std::fclose(out);
  SurfaceOptions o;
  o.slope = k;
  GraphSurfaceSearch2D s(o);
  double a = 0.0;
  const double t = seconds([&] { a = s.run(FieldView{&g, v.data()}).average; });
  std::printf("%.17g %.6g\n", a * static_cast<double>(n), t);  // sum over columns, seconds
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::printf("# liqcrit bench_surfaces, one thread, %s\n", argc > 1 ? argv[1] : "");
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "2d") return bench2D(argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 4096);
  if (what == "frames") return benchFrames(argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 10000);
  if (what == "3d" && argc >= 5)
    return bench3D(std::strtoul(argv[2], nullptr, 10), std::strtoul(argv[3], nullptr, 10), argv[4],
                   argc > 5 && std::string(argv[5]) == "plain");
  if (what == "refine") return benchRefine();
  if (what == "dump" && argc >= 5)
    return dump(std::strtoul(argv[2], nullptr, 10), std::atoi(argv[3]), argv[4]);
  std::fprintf(stderr, "usage: see the header of tests/bench/bench_surfaces.cpp\n");
  return 2;
}
