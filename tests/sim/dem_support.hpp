// Small scenes and packings for the DEM tests.
#pragma once

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::sim::test {

// Monodisperse 1 mm discs, no walls unless added; kappa = 100 at sigma_n = 2.4 MPa.
inline SceneDef unitScene(double restitution = 0.5, double friction = 0.5,
                          double stepsPerContact = 20.0) {
  SceneDef s;
  s.grains.diameter_min = s.grains.diameter_max = s.grains.diameter_mean = 1e-3;
  s.contact.restitution = restitution;
  s.contact.friction = friction;
  s.contact.steps_per_contact = stepsPerContact;
  return s;
}

inline PackedGrain grain(double x, double z, double vx, double vz, double r,
                         GrainKind kind = GrainKind::kFree) {
  PackedGrain g;
  g.x = x;
  g.z = z;
  g.vx = vx;
  g.vz = vz;
  g.radius = r;
  g.kind = kind;
  return g;
}

// A small sheared layer: 10 x 5 grains, short compaction and shear.
inline SceneDef smallLayerScene() {
  SceneDef s;
  s.seed = 42;
  s.grains.columns = 10;
  s.grains.rows = 5;
  s.shear.compaction_window = 5e-4;
  s.shear.compaction_max_time = 0.02;
  s.shear.compaction_speed = 3.0;
  s.shear.duration = 2e-3;
  s.output.series_interval = 1e-4;
  s.output.frame_interval = 1e-3;
  return s;
}

// smallLayerScene()'s loose packing compacted once per test process (compact() with the scene's
// own criteria), for tests that start many worlds from one settled state.
inline const Packing& compactedSmallLayer() {
  static const Packing p = [] {
    const SceneDef scene = smallLayerScene();
    World w(scene, generateLoosePacking(scene));
    compact(w);
    return w.packing();
  }();
  return p;
}

// The message of loadScene's InputError for the override `set` ("" when the scene is valid).
inline std::string refusal(const std::string& set) {
  try {
    loadScene("", {set}, "t.ini");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

inline std::string sourcePath(const std::string& rel) {
  const char* root = std::getenv("LIQCRIT_SOURCE_DIR");
  return std::string(root ? root : ".") + "/" + rel;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace liqcrit::sim::test
