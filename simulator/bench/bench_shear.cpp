// Throughput of the simulator on a scene in steady shear (default: datasets/scenes/dry.ini),
// in particle-steps per second (all grains, walls included, as LAMMPS counts atoms).
// Prepares the packing (or loads --packing), shears --warmup seconds to reach steady shear,
// then times --steps steps from that state for each thread count (best of --repeats). With
// --lammps-data/--lammps-params it also writes that steady state and the matching parameters
// for simulator/bench/lammps/in.dry_shear. Run everything with simulator/bench/run_bench.sh.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "../src/world_state.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/world.hpp"

namespace {

using namespace liqcrit::sim;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw liqcrit::InputError("cannot open " + path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void writeLammps(const World& w, const std::string& dataPath, const std::string& paramsPath) {
  const Packing p = w.packing();
  const SceneDef& s = w.scene();
  const ContactScales& sc = w.scales();
  // The LAMMPS comparison is of the linear law (gran/hooke/history).
  const LinearSpringDashpot& law = std::get<LinearSpringDashpot>(sc.law);
  std::ofstream d(dataPath);
  double zmin = 1e300, zmax = -1e300;
  std::size_t nTop = 0;
  double topMass = 0.0;
  for (const PackedGrain& g : p.grains) {
    zmin = std::min(zmin, g.z - g.radius);
    zmax = std::max(zmax, g.z + g.radius);
    if (g.kind == GrainKind::kTop) {
      ++nTop;
      topMass += s.walls.top_mass_scale * s.grains.density * std::numbers::pi * g.radius * g.radius;
    }
  }
  d.precision(17);
  d << "LAMMPS data file: liqcrit dry shear, steady state\n\n"
    << p.grains.size() << " atoms\n3 atom types\n\n"
    << 0.0 << " " << p.lx << " xlo xhi\n"
    << zmin - 1e-3 << " " << zmax + 5e-3 << " ylo yhi\n"
    << -5e-4 << " " << 5e-4 << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    const PackedGrain& g = p.grains[k];
    // type 1 free, 2 bottom wall, 3 top wall; density is reset per disc area in the input.
    d << k + 1 << " " << static_cast<int>(g.kind) + 1 << " " << 2.0 * g.radius << " "
      << s.grains.density << " " << g.x << " " << g.z << " 0\n";
  }
  d << "\nVelocities\n\n";
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    const PackedGrain& g = p.grains[k];
    d << k + 1 << " " << g.vx << " " << g.vz << " 0 0 0 " << g.spin << "\n";
  }
  // LAMMPS gran/hooke/history damps with m_eff * gamma * v: one gamma for all pairs, taken for
  // a pair of mean grains (liqcrit uses 2 zeta sqrt(m* k_n) per pair).
  const double rMean = 0.5 * s.grains.diameter_mean;
  const double mEff = 0.5 * s.grains.density * std::numbers::pi * rMean * rMean;
  const double gammaN = 2.0 * law.zeta * std::sqrt(law.kn / mEff);
  std::ofstream v(paramsPath);
  v.precision(17);
  v << "variable kn equal " << law.kn << "\n"
    << "variable kt equal " << law.kt << "\n"
    << "variable gamman equal " << gammaN << "\n"
    << "variable gammat equal " << s.contact.tangential_damping_ratio * gammaN << "\n"
    << "variable xmu equal " << s.contact.friction << "\n"
    << "variable dt equal " << sc.timeStep << "\n"
    << "variable skin equal " << s.contact.skin * s.grains.diameter_mean << "\n"
    << "variable density equal " << s.grains.density << "\n"
    << "variable vshear equal " << s.shear.velocity << "\n"
    << "variable topmass equal " << topMass / static_cast<double>(nTop) << "\n"
    << "variable topforce equal " << -s.shear.normal_stress * p.lx / static_cast<double>(nTop)
    << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenePath, packingPath, lammpsData, lammpsParams, csvPath, savePacking;
  double warmup = 0.01;
  long steps = 20000;
  int repeats = 3;
  std::vector<int> threads = {1, 2};
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::cerr << a << ": missing value\n";
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--scene")
      scenePath = next();
    else if (a == "--packing")
      packingPath = next();
    else if (a == "--save-packing")
      savePacking = next();
    else if (a == "--warmup")
      warmup = std::stod(next());
    else if (a == "--steps")
      steps = std::stol(next());
    else if (a == "--repeats")
      repeats = std::stoi(next());
    else if (a == "--lammps-data")
      lammpsData = next();
    else if (a == "--lammps-params")
      lammpsParams = next();
    else if (a == "--csv")
      csvPath = next();
    else if (a == "--threads") {
      threads.clear();
      std::stringstream ss(next());
      std::string t;
      while (std::getline(ss, t, ',')) threads.push_back(std::stoi(t));
    } else {
      std::cerr << "usage: liqcrit_bench_shear [--scene INI] [--packing FILE] [--save-packing F]"
                   " [--warmup S] [--steps N] [--repeats R] [--threads 1,2] [--csv FILE]"
                   " [--lammps-data FILE --lammps-params FILE]\n";
      return a == "--help" ? 0 : 2;
    }
  }
  try {
    if (scenePath.empty()) {
      const char* root = std::getenv("LIQCRIT_SOURCE_DIR");
      scenePath = std::string(root ? root : ".") + "/datasets/scenes/dry.ini";
    }
    const SceneDef scene = loadScene(readText(scenePath), {}, scenePath);
    Packing start;
    if (!packingPath.empty()) {
      start = parsePacking(readText(packingPath), packingPath);
    } else {
      World w(scene, generateLoosePacking(scene));
      const CompactionResult c = compact(w);
      std::fprintf(stderr, "compacted: porosity %.4f after %.3g s\n", c.porosity, c.time);
      start = w.packing();
    }
    // Steady shear from the prepared packing.
    Packing steady;
    {
      World w(scene, start);
      w.setPhase(Phase::kShear);
      const long n = std::lround(warmup / w.timeStep());
      for (long k = 0; k < n; ++k) w.step();
      steady = w.packing();
      std::fprintf(stderr, "warm-up: %ld steps of shear; coordination %.2f\n", n,
                   w.diagnostics().coordinationNumber);
      if (!lammpsData.empty()) writeLammps(w, lammpsData, lammpsParams);
    }
    if (!savePacking.empty()) std::ofstream(savePacking) << formatPacking(steady);
    std::FILE* csv = csvPath.empty() ? nullptr : std::fopen(csvPath.c_str(), "w");
    if (csv) std::fprintf(csv, "code,threads,grains,steps,seconds,particle_steps_per_s\n");
    for (int t : threads) {
      double best = 1e300;
      std::size_t grains = 0;
      for (int r = 0; r < repeats; ++r) {
        WorldOptions o;
        o.threads = t;
        World w(scene, steady, o);
        w.setPhase(Phase::kShear);
        for (int k = 0; k < 500; ++k) w.step();  // history and caches warm
        const auto t0 = std::chrono::steady_clock::now();
        for (long k = 0; k < steps; ++k) w.step();
        const double sec =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        best = std::min(best, sec);
        grains = w.grainCount();
      }
      const double rate = static_cast<double>(steps) * static_cast<double>(grains) / best;
      std::printf("liqcrit threads=%d grains=%zu steps=%ld seconds=%.4f particle-steps/s=%.4g\n", t,
                  grains, steps, best, rate);
      if (csv) std::fprintf(csv, "liqcrit,%d,%zu,%ld,%.6f,%.6g\n", t, grains, steps, best, rate);
    }
    if (csv) std::fclose(csv);
  } catch (const liqcrit::InputError& e) {
    std::cerr << "liqcrit_bench_shear: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
