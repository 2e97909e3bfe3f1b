// World: construction from a Packing, the step as a list of stages, and on-request outputs.
#include "liqcrit/sim/world.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "liqcrit/error.hpp"
#include "liqcrit/sim/checkpoint.hpp"
#include "world_state.hpp"

namespace liqcrit::sim {

const char* stageName(Stage stage) {
  switch (stage) {
    case Stage::kIntegratePositions:
      return "integratePositions";
    case Stage::kUpdateNeighbours:
      return "updateNeighbours";
    case Stage::kComputeContacts:
      return "computeContacts";
    case Stage::kGatherForces:
      return "gatherForces";
    case Stage::kFluidForces:
      return "fluidForces";
    case Stage::kBodyForces:
      return "bodyForces";
    case Stage::kIntegrateVelocities:
      return "integrateVelocities";
    case Stage::kCount:
      break;
  }
  return "?";
}

void GrainArrays::resize(std::size_t n) {
  for (auto* v : movingFields()) v->assign(n, 0.0);
  x0.assign(n, 0.0);
  z0.assign(n, 0.0);
  id.assign(n, 0);
}

void GrainArrays::permuteFront(const std::vector<std::uint32_t>& order,
                               std::vector<double>& scratch, std::vector<std::uint32_t>& sid) {
  const std::size_t n = order.size();
  scratch.resize(n);
  for (auto* v : movingFields()) {
    for (std::size_t k = 0; k < n; ++k) scratch[k] = (*v)[order[k]];
    std::copy(scratch.begin(), scratch.end(), v->begin());
  }
  sid.resize(n);
  for (std::size_t k = 0; k < n; ++k) sid[k] = id[order[k]];
  std::copy(sid.begin(), sid.end(), id.begin());
}

namespace {

// The neighbour rebuild, then walls.friction on the free-wall pairs (the law's per-pair
// constant; without the key every pair keeps contact.friction).
void rebuildPairs(World::State& s) {
  rebuildNeighbours(s);
  if (s.scene.walls.friction)
    s.pairs.law->setWallFriction(s.pairs.j, s.nFree, *s.scene.walls.friction);
}

void evaluateForces(World::State& s) {
  computeContacts(s);
  gatherForces(s);
  applyGravity(s);
}

}  // namespace

World::World(const SceneDef& scene, const Packing& packing, WorldOptions options)
    : s_(std::make_unique<State>()) {
  State& s = *s_;
  s.scene = scene;
  s.scales = deriveScales(scene);
  s.pairs.law = makePairLawData(s.scales.law);
  s.options = options;
  if (s.options.threads < 1) s.options.threads = 1;
  s.lx = packing.lx;
  s.bottomZ = packing.bottomZ;
  s.top.z = packing.topZ;
  s.top.vz = packing.topVz;
  s.skin = scene.contact.skin * scene.grains.diameter_mean;
  const std::size_t n = packing.grains.size();
  s.g.resize(n);
  // Free grains first, then bottom, then top; each group in id order.
  std::size_t slot = 0;
  for (GrainKind kind : {GrainKind::kFree, GrainKind::kBottom, GrainKind::kTop}) {
    for (std::size_t k = 0; k < n; ++k) {
      const PackedGrain& pg = packing.grains[k];
      if (pg.kind != kind) continue;
      GrainArrays& g = s.g;
      g.x[slot] = pg.x;
      g.z[slot] = pg.z;
      g.vx[slot] = pg.vx;
      g.vz[slot] = pg.vz;
      g.spin[slot] = pg.spin;
      g.angle[slot] = pg.angle;
      g.radius[slot] = pg.radius;
      g.id[slot] = static_cast<std::uint32_t>(k);
      const double m = scene.grains.density * std::numbers::pi * pg.radius * pg.radius;
      if (kind == GrainKind::kFree) {
        g.mass[slot] = m;
        g.invMass[slot] = 1.0 / m;
        g.invInertia[slot] = 2.0 / (m * pg.radius * pg.radius);
        ++s.nFree;
      } else if (kind == GrainKind::kBottom) {
        ++s.nBottom;
      } else {
        s.top.mass += scene.walls.top_mass_scale * m;
        ++s.nTop;
      }
      s.maxRadius = std::max(s.maxRadius, pg.radius);
      ++slot;
    }
  }
  const double cut = 2.0 * s.maxRadius + s.skin;
  if (!(s.lx >= 2.0 * cut))
    throw InputError("packing: periodic length " + std::to_string(s.lx) +
                     " m is shorter than twice the neighbour cut-off " + std::to_string(cut) +
                     " m");
  rebuildPairs(s);
  evaluateForces(s);
  s.top.sumShear = s.top.sumNormal = 0.0;
  s.top.sumSteps = 0;
}

World::~World() = default;

void World::step() {
  State& s = *s_;
  using Clock = std::chrono::steady_clock;
  Clock::time_point t0 = s.options.profile ? Clock::now() : Clock::time_point{};
  auto mark = [&](Stage stage) {
    if (!s.options.profile) return;
    const Clock::time_point t1 = Clock::now();
    s.profile.seconds[static_cast<int>(stage)] += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };

  integratePositions(s);
  mark(Stage::kIntegratePositions);
  if (needsNeighbourRebuild(s)) rebuildPairs(s);
  mark(Stage::kUpdateNeighbours);
  // Nothing but the contacts forces the free grains: the threaded contact loop may kick them.
  s.kickInContacts = !s.fluid && s.scene.grains.gravity == 0.0;
  computeContacts(s);
  s.kickInContacts = false;  // no kick from a force evaluation outside the step
  mark(Stage::kComputeContacts);
  gatherForces(s);
  mark(Stage::kGatherForces);
  if (s.fluid) {
    FluidStepContext ctx = fluidContext();
    s.fluid->addForces(ctx);
    s.top.fluidFz = ctx.topWallForceZ;
    mark(Stage::kFluidForces);
  }
  if (s.scene.grains.gravity != 0.0) {
    applyGravity(s);
    mark(Stage::kBodyForces);
  }
  integrateVelocities(s);
  mark(Stage::kIntegrateVelocities);
  s.steps += 1;
  s.profile.steps += 1;
}

void World::setPhase(Phase phase) {
  s_->phase = phase;
}
Phase World::phase() const {
  return s_->phase;
}
FluidStepContext World::fluidContext() {
  const State& s = *s_;
  FluidStepContext ctx;
  ctx.time = s.time;
  ctx.dt = s.scales.timeStep;
  ctx.lx = s.lx;
  ctx.bottomZ = s.bottomZ;
  ctx.topZ = s.top.z;
  ctx.topVz = s.top.vz;
  ctx.grains = grains();
  return ctx;
}

void World::setFluidCoupling(std::unique_ptr<FluidCoupling> fluid) {
  s_->fluid = std::move(fluid);
}
double World::time() const {
  return s_->time;
}
std::uint64_t World::stepCount() const {
  return s_->steps;
}
double World::timeStep() const {
  return s_->scales.timeStep;
}
const ContactScales& World::scales() const {
  return s_->scales;
}
const SceneDef& World::scene() const {
  return s_->scene;
}
double World::lx() const {
  return s_->lx;
}
std::size_t World::grainCount() const {
  return s_->g.size();
}
std::size_t World::freeGrainCount() const {
  return s_->nFree;
}
const StepProfile& World::profile() const {
  return s_->profile;
}

GrainView World::grains() {
  State& s = *s_;
  GrainView v;
  v.count = s.g.size();
  v.freeCount = s.nFree;
  v.x = s.g.x.data();
  v.z = s.g.z.data();
  v.vx = s.g.vx.data();
  v.vz = s.g.vz.data();
  v.spin = s.g.spin.data();
  v.radius = s.g.radius.data();
  v.mass = s.g.mass.data();
  v.id = s.g.id.data();
  v.fx = s.g.fx.data();
  v.fz = s.g.fz.data();
  return v;
}

ContactForcesView World::contactForces() const {
  const State& s = *s_;
  ContactForcesView v;
  v.pairs = s.pairs.size();
  v.grains = s.g.size();
  v.i = s.pairs.i.data();
  v.j = s.pairs.j.data();
  v.shiftX = s.pairs.shiftX.data();
  v.fx = s.pairs.fx.data();
  v.fz = s.pairs.fz.data();
  v.x = s.g.x.data();
  v.z = s.g.z.data();
  return v;
}

LayerDiagnostics World::diagnostics() const {
  const State& s = *s_;
  LayerDiagnostics d;
  d.wallHeight = s.top.z - s.bottomZ;
  double solid = 0.0, ke = 0.0;
  for (std::size_t k = 0; k < s.g.size(); ++k) {
    const double r = s.g.radius[k];
    const double area = std::numbers::pi * r * r;
    solid += k < s.nFree ? area : 0.5 * area;  // a wall grain's centre sits on the line
  }
  for (std::size_t k = 0; k < s.nFree; ++k) {
    const double m = s.g.mass[k], r = s.g.radius[k];
    ke += 0.5 * m * (s.g.vx[k] * s.g.vx[k] + s.g.vz[k] * s.g.vz[k]) +
          0.25 * m * r * r * s.g.spin[k] * s.g.spin[k];
  }
  d.porosity = s.nTop > 0 ? 1.0 - solid / (s.lx * d.wallHeight) : 0.0;
  d.kineticEnergy = ke;
  const double mid = 0.5 * (s.bottomZ + s.top.z);
  double px = 0.0;
  for (std::size_t k = 0; k < s.nFree; ++k)
    if (s.g.z[k] > mid) px += s.g.mass[k] * s.g.vx[k];
  d.upperMomentumX = px;
  std::size_t ends = 0;  // contact ends on free grains
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const std::uint32_t a = s.pairs.i[k], b = s.pairs.j[k];
    const double dx = s.g.x[b] + s.pairs.shiftX[k] - s.g.x[a], dz = s.g.z[b] - s.g.z[a];
    const double rs = s.g.radius[a] + s.g.radius[b];
    if (dx * dx + dz * dz < rs * rs) ends += b < s.nFree ? 2 : 1;
  }
  d.coordinationNumber = s.nFree ? static_cast<double>(ends) / static_cast<double>(s.nFree) : 0.0;
  return d;
}

WallForceAverage World::takeWallForceAverage() {
  TopWall& t = s_->top;
  WallForceAverage a;
  a.steps = t.sumSteps;
  if (t.sumSteps > 0) {
    a.shearForce = t.sumShear / static_cast<double>(t.sumSteps);
    a.normalForce = t.sumNormal / static_cast<double>(t.sumSteps);
  }
  t.sumShear = t.sumNormal = 0.0;
  t.sumSteps = 0;
  return a;
}

namespace {

GrainKind kindOf(const World::State& s, std::size_t k) {
  if (k < s.nFree) return GrainKind::kFree;
  return k < s.nFree + s.nBottom ? GrainKind::kBottom : GrainKind::kTop;
}

}  // namespace

GrainSnapshot World::snapshot() const {
  const State& s = *s_;
  const std::size_t n = s.g.size();
  GrainSnapshot o;
  for (auto* v : {&o.x, &o.z, &o.vx, &o.vz, &o.spin, &o.angle, &o.radius, &o.contactForce})
    v->assign(n, 0.0);
  o.kind.assign(n, 0);
  std::vector<double> force(n, 0.0);
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const double f = std::hypot(s.pairs.fx[k], s.pairs.fz[k]);
    force[s.pairs.i[k]] += f;
    force[s.pairs.j[k]] += f;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t id = s.g.id[k];
    o.x[id] = wrapX(s.g.x[k], s.lx);
    o.z[id] = s.g.z[k];
    o.vx[id] = s.g.vx[k];
    o.vz[id] = s.g.vz[k];
    o.spin[id] = s.g.spin[k];
    o.angle[id] = s.g.angle[k];
    o.radius[id] = s.g.radius[k];
    o.contactForce[id] = force[k];
    o.kind[id] = static_cast<std::uint8_t>(kindOf(s, k));
  }
  return o;
}

Packing World::packing() const {
  const State& s = *s_;
  const GrainSnapshot snap = snapshot();
  Packing p;
  p.lx = s.lx;
  p.bottomZ = s.bottomZ;
  p.topZ = s.top.z;
  p.topVz = s.top.vz;
  p.time = s.time;
  p.grains.resize(snap.x.size());
  for (std::size_t id = 0; id < snap.x.size(); ++id) {
    PackedGrain& g = p.grains[id];
    g.x = snap.x[id];
    g.z = snap.z[id];
    g.vx = snap.vx[id];
    g.vz = snap.vz[id];
    g.spin = snap.spin[id];
    g.angle = snap.angle[id];
    g.radius = snap.radius[id];
    g.kind = static_cast<GrainKind>(snap.kind[id]);
  }
  return p;
}

double World::totalMechanicalEnergy() const {
  const State& s = *s_;
  double e = diagnostics().kineticEnergy;
  const double gacc = s.scene.grains.gravity;
  for (std::size_t k = 0; k < s.nFree; ++k) e += s.g.mass[k] * gacc * s.g.z[k];
  for (std::size_t k = 0; k < s.pairs.size(); ++k) {
    const std::uint32_t a = s.pairs.i[k], b = s.pairs.j[k];
    const double dx = s.g.x[b] + s.pairs.shiftX[k] - s.g.x[a], dz = s.g.z[b] - s.g.z[a];
    const double delta = s.g.radius[a] + s.g.radius[b] - std::sqrt(dx * dx + dz * dz);
    if (delta <= 0.0) continue;
    e += s.pairs.law->energy(k, delta, s.g.radius[a], s.g.radius[b]);
  }
  if (s.top.mass > 0.0)
    e += 0.5 * s.top.mass * s.top.vz * s.top.vz +
         (s.scene.shear.normal_stress * s.lx + s.top.mass * gacc) * s.top.z;
  return e;
}

namespace {
void archivePairLaw(CheckpointWriter& out, const PairLawData& law) {
  law.save(out);
}
void archivePairLaw(CheckpointReader& in, PairLawData& law) {
  law.load(in);
}

// The same list of members for saving and loading (Archive: CheckpointWriter or Reader).
template <class Archive, class State>
void archiveState(Archive& a, State& s) {
  auto io = [&](const char* name, auto& v) { a.io(name, v); };
  io("phase", s.phase);
  io("lx", s.lx);
  io("bottom_z", s.bottomZ);
  io("time", s.time);
  io("steps", s.steps);
  io("n_free", s.nFree);
  io("n_bottom", s.nBottom);
  io("n_top", s.nTop);
  io("skin", s.skin);
  io("max_radius", s.maxRadius);
  io("free_max_displacement2", s.freeMaxDisplacement2);
  auto& g = s.g;
  io("x", g.x), io("z", g.z), io("vx", g.vx), io("vz", g.vz), io("spin", g.spin);
  io("fx", g.fx), io("fz", g.fz), io("torque", g.torque), io("angle", g.angle);
  io("radius", g.radius), io("mass", g.mass), io("inv_mass", g.invMass);
  io("inv_inertia", g.invInertia), io("id", g.id), io("x0", g.x0), io("z0", g.z0);
  auto& p = s.pairs;
  io("pair_i", p.i), io("pair_j", p.j), io("pair_shift_x", p.shiftX);
  archivePairLaw(a, *p.law);  // the law's constants and states
  io("pair_fx", p.fx), io("pair_fz", p.fz), io("pair_ti", p.ti), io("pair_tj", p.tj);
  io("pair_first_begin", p.firstBegin), io("pair_second_begin", p.secondBegin);
  io("pair_second", p.secondPair);
  io("top_wall", s.top);
}
}  // namespace

void World::saveState(CheckpointWriter& out) const {
  archiveState(out, *s_);
}

namespace {

// A checkpoint is untrusted input: every count, size and index it holds is checked against the
// grain and pair counts before the engine uses one (an index out of range would be a write out
// of bounds in snapshot() or the neighbour rebuild). Throws InputError naming the variable.
void checkLoadedState(const World::State& s, const std::string& path) {
  auto fail = [&](const std::string& name, const std::string& what) {
    throw InputError("checkpoint " + path + ": " + name + ": " + what);
  };
  const GrainArrays& g = s.g;
  const std::size_t n = g.x.size();
  if (n == 0 || n > std::numeric_limits<std::uint32_t>::max() - 1) fail("x", "no grains");
  const std::pair<const char*, const std::vector<double>*> grainArrays[] = {
      {"z", &g.z},
      {"vx", &g.vx},
      {"vz", &g.vz},
      {"spin", &g.spin},
      {"fx", &g.fx},
      {"fz", &g.fz},
      {"torque", &g.torque},
      {"angle", &g.angle},
      {"radius", &g.radius},
      {"mass", &g.mass},
      {"inv_mass", &g.invMass},
      {"inv_inertia", &g.invInertia},
      {"x0", &g.x0},
      {"z0", &g.z0}};
  for (const auto& [name, v] : grainArrays)
    if (v->size() != n) fail(name, "not one value per grain (" + std::to_string(n) + ")");
  if (g.id.size() != n) fail("id", "not one value per grain");
  if (s.nFree > n || s.nBottom > n || s.nTop > n || s.nFree + s.nBottom + s.nTop != n)
    fail("n_free", "n_free + n_bottom + n_top is not the grain count " + std::to_string(n));
  std::vector<char> seen(n, 0);
  for (std::uint32_t id : g.id) {
    if (id >= n || seen[id])
      fail("id", "grain id " + std::to_string(id) + " out of range or repeated");
    seen[id] = 1;
  }
  const PairList& p = s.pairs;
  const std::size_t np = p.i.size();
  const std::pair<const char*, std::size_t> pairSizes[] = {
      {"pair_j", p.j.size()},        {"pair_shift_x", p.shiftX.size()},
      {"pair_state", p.law->size()}, {"pair_fx", p.fx.size()},
      {"pair_fz", p.fz.size()},      {"pair_ti", p.ti.size()},
      {"pair_tj", p.tj.size()},      {"pair_second", p.secondPair.size()}};
  for (const auto& [name, size] : pairSizes)
    if (size != np) fail(name, "not one value per pair (" + std::to_string(np) + ")");
  for (std::size_t k = 0; k < np; ++k)
    if (p.i[k] >= s.nFree || p.j[k] >= n || p.i[k] >= p.j[k])
      fail("pair_i, pair_j", "pair " + std::to_string(k) + " has grain indices out of range");
  for (const auto& [name, begin] : {std::pair{"pair_first_begin", &p.firstBegin},
                                    std::pair{"pair_second_begin", &p.secondBegin}}) {
    if (begin->size() != n + 1) fail(name, "not one value per grain + 1");
    if ((*begin)[0] != 0 || (*begin)[n] != np) fail(name, "does not span the pair list");
    for (std::size_t a = 0; a < n; ++a)
      if ((*begin)[a] > (*begin)[a + 1]) fail(name, "decreases at grain " + std::to_string(a));
  }
  for (std::uint32_t q : p.secondPair)
    if (q >= np) fail("pair_second", "pair index " + std::to_string(q) + " out of range");
  if (s.phase != Phase::kCompaction && s.phase != Phase::kShear) fail("phase", "unknown phase");
  // Positions inside the period (give or take one period: x is wrapped at rebuilds) and within
  // a layer's height of the walls; finite motion (the fluid's kernels index cells by them).
  const double height = s.top.z - s.bottomZ;
  if (!(std::isfinite(s.bottomZ) && std::isfinite(height) && height >= 0.0))
    fail("top_wall", "not a finite wall position above bottom_z");
  const double margin = height + 4.0 * s.maxRadius + s.skin;
  for (std::size_t k = 0; k < n; ++k) {
    if (!(g.x[k] >= -s.lx && g.x[k] <= 2.0 * s.lx))
      fail("x", "grain " + std::to_string(k) + " outside the period");
    if (!(g.z[k] >= s.bottomZ - margin && g.z[k] <= s.top.z + margin))
      fail("z", "grain " + std::to_string(k) + " outside the layer");
    if (!std::isfinite(g.vx[k] + g.vz[k] + g.spin[k] + g.angle[k]))
      fail("vx", "grain " + std::to_string(k) + " has a non-finite velocity or angle");
  }
  for (double r : g.radius)
    if (!(r > 0.0 && r <= s.maxRadius)) fail("radius", "a radius outside (0, max_radius]");
  if (!(s.skin >= 0.0 && std::isfinite(s.maxRadius) && std::isfinite(s.skin)))
    fail("skin", "not a finite length >= 0");
  // The cell grid of the neighbour rebuild is lx / (2 max_radius + skin) columns wide.
  if (!(s.lx > 0.0 && s.lx / (2.0 * s.maxRadius + s.skin) < 1e7))
    fail("lx", "not a positive length of fewer than 1e7 cells");
}

}  // namespace

void World::loadState(CheckpointReader& in) {
  archiveState(in, *s_);
  checkLoadedState(*s_, in.path());
  State& s = *s_;
  balanceBlocks(s);
  if (s.scene.walls.friction)
    s.pairs.law->setWallFriction(s.pairs.j, s.nFree, *s.scene.walls.friction);
}

std::uint64_t World::stateHash() const {
  const GrainSnapshot snap = snapshot();
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const std::vector<double>& v) {
    for (double d : v) {
      unsigned char b[sizeof(double)];
      std::memcpy(b, &d, sizeof d);
      for (unsigned char c : b) h = (h ^ c) * 1099511628211ull;
    }
  };
  mix(snap.x);
  mix(snap.z);
  mix(snap.vx);
  mix(snap.vz);
  mix(snap.spin);
  mix({s_->top.z});
  return h;
}

}  // namespace liqcrit::sim
