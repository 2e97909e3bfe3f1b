// Packing: a set of grains and walls, as generated (loose) or as prepared (compacted). This is
// what a World is built from and what `output.packing` saves, so later runs can start from a
// prepared layer. Text form: formatPacking / parsePacking (exact, hexadecimal floats).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::sim {

enum class GrainKind : std::uint8_t {
  kFree = 0,    // integrated
  kBottom = 1,  // glued to the fixed bottom wall
  kTop = 2,     // glued to the top wall (a rigid body: shear velocity + servo)
};

struct PackedGrain {
  double x = 0.0, z = 0.0;    // centre (m)
  double vx = 0.0, vz = 0.0;  // velocity (m/s)
  double spin = 0.0;          // angular velocity (rad/s, counter-clockwise in the x-z plane)
  double angle = 0.0;         // rotation since generation (rad)
  double radius = 0.0;        // m
  GrainKind kind = GrainKind::kFree;
};

struct Packing {
  double lx = 0.0;                  // periodic length in x (m)
  double bottomZ = 0.0;             // centre line of the bottom wall grains (m)
  double topZ = 0.0;                // centre line of the top wall grains (m)
  double topVz = 0.0;               // top wall vertical velocity (m/s)
  double time = 0.0;                // simulated time of preparation (s)
  std::vector<PackedGrain> grains;  // in id order
};

// A loose packing for the scene: walls of glued grains at z = 0 and at the top, free grains on
// a jittered lattice between them with small random velocities. Deterministic in scene.seed.
Packing generateLoosePacking(const SceneDef& scene);

// Diameters drawn as the scene says (clipped Gaussian), n of them, from `rng_stream`.
std::vector<double> drawDiameters(const GrainsDef& grains, std::uint64_t seed, std::uint64_t stream,
                                  std::size_t n);

std::string formatPacking(const Packing& packing);
// Throws InputError naming `source` on malformed text.
Packing parsePacking(const std::string& text, const std::string& source);

}  // namespace liqcrit::sim
