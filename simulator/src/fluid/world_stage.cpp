// The pore fluid as the World's fluid stage, and its run-file outputs (world_stage.hpp).
// Grains count with the part of their disc inside the layer (discAreaInside, grains_view.hpp),
// so a wall grain centred on its wall line counts half.
#include "liqcrit/sim/fluid/world_stage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "../output/in_run_criteria.hpp"
#include "../output/surface_traction.hpp"
#include "../world_state.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/sim/fluid/grid_pressure.hpp"
#include "liqcrit/sim/fluid/pore_pressure_model.hpp"
#include "liqcrit/sim/fluid/stability.hpp"

namespace liqcrit::sim::fluid {

FluidOptions fluidOptionsFromScene(const SceneDef& scene) {
  const FluidDef& f = scene.fluid;
  FluidOptions o;
  o.model = f.model;
  o.bottom = o.top = f.boundary;
  o.compressibility = f.compressibility;
  o.viscosity = f.viscosity;
  o.storage = f.storage_porosity;
  o.permeability.model =
      f.permeability_carman_kozeny ? PermeabilityModel::kCarmanKozeny : PermeabilityModel::kImposed;
  if (!f.permeability_carman_kozeny) o.permeability.imposed = f.permeability;
  o.permeability.grainDiameter = scene.grains.diameter_mean;
  o.permeability.kozenyConstant = f.kozeny_constant;
  o.cellSize = f.grid_spacing;
  o.lumpedRatioMax = f.lumped_ratio_max;
  o.substeps = f.substeps;
  o.coefficientTolerance = f.coefficient_tolerance;
  o.solver = f.solver;
  return o;
}

namespace {

// The radius of the disc with the area of the part of grain (r, z) inside the layer.
inline double insideRadius(double r, double z, const WallsState& walls) {
  const double inside = std::min(z - walls.zBottom, walls.zTop - z);
  return inside >= r ? r : std::sqrt(discAreaInside(r, inside) / std::numbers::pi);
}

// Coupling stability at the scene's step and lightest grain, with fluid step dtFluid.
bool couplingStable(const SceneDef& scene, const FluidOptions& o, const ContactScales& scales,
                    double porosity, double dtFluid, std::string* message) {
  CouplingCheck check;
  check.dt = dtFluid;
  check.minGrainMass = scales.massMin;
  check.minGrainRadius = 0.5 * scene.grains.diameter_min;
  check.cellSize = o.cellSize;
  check.porosity = std::clamp(porosity, o.porosityMin, o.porosityMax);
  try {
    checkStability(o, check);
    return true;
  } catch (const InputError& e) {
    if (message) *message = std::string("scene [fluid]: ") + e.what();
    return false;
  }
}

// Sub-cycling (fluid.substeps = N > 1): P and the grain forces are held for N steps. A held
// (delayed) restoring force F(t) = -k x(t - tau) ~ -k x + k tau v is anti-damped with growth
// rate omega_f^2 tau / 2, tau ~ N dt / 2: in the paper's drained layer (k = 1e-14 m^2) N = 4
// already blew the layer apart, while N = 1 is stable. So automatic (0) means 1, and N > 1 is
// accepted only when the coupling check passes at 10 N dt (then omega_f N dt <~ 0.1).
int chooseSubsteps(const SceneDef& scene, const FluidOptions& o, const World& world) {
  if (o.substeps <= 1) return 1;
  std::string message;
  if (!couplingStable(scene, o, world.scales(), world.diagnostics().porosity,
                      10.0 * o.substeps * world.timeStep(), &message))
    throw InputError("fluid.substeps = " + std::to_string(o.substeps) +
                     ": held fluid forces would be anti-damped (" + message +
                     " at 10 x substeps x dt); use fluid.substeps = 1");
  return o.substeps;
}

class WorldFluidStage final : public FluidCoupling {
 public:
  WorldFluidStage(const SceneDef& scene, const FluidOptions& options, World& world)
      : options_(options),
        world_(world),
        criterionInterval_(scene.criterion.interval),
        criterionSlope_(scene.criterion.slope),
        sigmaN_(scene.shear.normal_stress) {
    const FluidStepContext ctx = world.fluidContext();
    const WallsState walls{ctx.bottomZ, ctx.topZ, 0.0, ctx.topVz};
    const GrainView& g = ctx.grains;
    view(g, walls, g.vx, g.vz);
    dt_ = ctx.dt;
    choice_ = chooseModel(options_, view_, walls, ctx.lx, dt_);
    model_ = makePorePressureModel(options_, view_, walls, ctx.lx, dt_);
    substeps_ = chooseSubsteps(scene, options_, world);
    grainForces_ = model_->kind() == FluidModel::kGrid;
    // Positions at the last fluid update, by permanent grain id.
    std::uint32_t maxId = 0;
    for (std::size_t k = 0; k < g.count; ++k) maxId = std::max(maxId, g.id[k]);
    lastX_.assign(maxId + 1, 0.0);
    lastZ_.assign(maxId + 1, 0.0);
    forceX_.assign(maxId + 1, 0.0);
    forceZ_.assign(maxId + 1, 0.0);
    remember(g, walls);
    lx_ = ctx.lx;
  }

  std::string describe() const override {
    const FluidGrid& g = model_->grid();
    std::ostringstream os;
    os << "fluid: " << toString(model_->kind()) << " model on " << g.nz << " x " << g.nx
       << " cells, updated every " << substeps_ << " step(s) (" << choice_.reason << ")";
    return os.str();
  }
  int nonConvergedSolves() const override { return model_->nonConvergedSolves(); }

  void save(CheckpointWriter& out) const override {
    const int kind = static_cast<int>(model_->kind());
    out.put("fluid_kind", kind);
    out.put("fluid_ratio", choice_.ratio);
    out.putText("fluid_reason", choice_.reason);
    archiveCounters(out, *this);
    model_->save(out);
  }

  void load(CheckpointReader& in) override {
    int kind = 0;
    in.get("fluid_kind", kind);
    in.get("fluid_ratio", choice_.ratio);
    choice_.reason = in.getText("fluid_reason");
    choice_.model = static_cast<FluidModel>(kind);
    if (choice_.model != model_->kind()) {
      // The automatic choice at the restored state differs from the run's: build the run's.
      FluidOptions o = options_;
      o.model = choice_.model;
      const FluidStepContext ctx = world_.fluidContext();
      const WallsState walls{ctx.bottomZ, ctx.topZ, 0.0, ctx.topVz};
      view(ctx.grains, walls, ctx.grains.vx, ctx.grains.vz);
      model_ = makePorePressureModel(o, view_, walls, ctx.lx, ctx.dt);
      grainForces_ = choice_.model == FluidModel::kGrid;
    }
    archiveCounters(in, *this);
    model_->load(in);
  }
  void addOutputs(RunFile& file, const World& world) override;

  // The stage's own state, one list for saving and loading (Self: const or not).
  template <class Archive, class Self>
  static void archiveCounters(Archive& a, Self& s) {
    a.io("fluid_substeps", s.substeps_);
    a.io("fluid_since_update", s.sinceUpdate_);
    a.io("fluid_dt", s.dt_);
    a.io("fluid_lx", s.lx_);
    a.io("fluid_last_x", s.lastX_);
    a.io("fluid_last_z", s.lastZ_);
    a.io("fluid_force_x", s.forceX_);
    a.io("fluid_force_z", s.forceZ_);
    a.io("fluid_last_bottom_z", s.lastBottomZ_);
    a.io("fluid_last_top_z", s.lastTopZ_);
    a.io("fluid_top_force", s.topForce_);
    a.io("criterion_since", s.sinceCriterion_);
    a.io("criterion_peaks", s.peak_);
  }

  void addForces(FluidStepContext& ctx) override {
    const GrainView& g = ctx.grains;
    if (++sinceUpdate_ == substeps_) update(ctx);
    ctx.topWallForceZ += topForce_;
    // Lumped: grad P = 0, only the wall feels the fluid. Every step (substeps = 1): update()
    // added the forces to the free grains already.
    if (!grainForces_ || substeps_ == 1) return;
    for (std::size_t k = 0; k < g.freeCount; ++k) {
      g.fx[k] += forceX_[g.id[k]];
      g.fz[k] += forceZ_[g.id[k]];
    }
  }

  const PorePressureModel& model() const { return *model_; }
  const ModelChoice& choice() const { return choice_; }
  int substeps() const { return substeps_; }
  // Grains at the last fluid update (for the porosity map).
  const GrainsView& grains() const { return view_; }

 private:
  // One fluid step over the last `substeps_` DEM steps, with the grains' mean velocity over
  // that interval (displacement / interval: exact pore-area bookkeeping, smooth in time; equal
  // to the half-step velocity when substeps = 1).
  void update(FluidStepContext& ctx) {
    const GrainView& g = ctx.grains;
    const double interval = substeps_ * ctx.dt;
    if (!grainForces_) {  // lumped: only the solid area and the walls matter
      const WallsState walls{ctx.bottomZ, ctx.topZ, (ctx.bottomZ - lastBottomZ_) / interval,
                             (ctx.topZ - lastTopZ_) / interval};
      view(g, walls, g.vx, g.vz);
      model_->advance(view_, walls, interval);
      topForce_ = model_->topWallForce();
      lastBottomZ_ = walls.zBottom;
      lastTopZ_ = walls.zTop;
      sinceUpdate_ = 0;
      noteCriteria();
      return;
    }
    const WallsState walls{ctx.bottomZ, ctx.topZ, (ctx.bottomZ - lastBottomZ_) / interval,
                           (ctx.topZ - lastTopZ_) / interval};
    const double* vx = g.vx;
    const double* vz = g.vz;
    if (substeps_ > 1) {
      // One pass over the grains: mean velocity over the interval and the positions remembered
      // for the next update. (Every step, the displacement over the step is dt times the
      // half-step velocity the grains have now, wall grains carrying their wall's velocity.)
      velX_.resize(g.count);
      velZ_.resize(g.count);
      const double perInterval = 1.0 / interval, halfLx = 0.5 * lx_;
      for (std::size_t k = 0; k < g.count; ++k) {
        const std::uint32_t id = g.id[k];
        const double x = g.x[k], z = g.z[k];
        double dx = x - lastX_[id];
        // x is re-wrapped at neighbour rebuilds: a jump of about lx is a wrap, not a motion.
        if (dx > halfLx || dx < -halfLx) dx -= lx_ * std::round(dx / lx_);
        velX_[k] = dx * perInterval;
        velZ_[k] = (z - lastZ_[id]) * perInterval;
        lastX_[id] = x;
        lastZ_[id] = z;
      }
      vx = velX_.data();
      vz = velZ_.data();
    }
    // The deposit clips the discs to the layer itself (no pass over the grains here).
    view_ = GrainsView{g.count, g.x, g.z, g.radius, vx, vz, true};
    model_->advance(view_, walls, interval);
    // Grid model (lumped returned above): the stencils of this deposit are reused. Every step,
    // the free grains' forces go straight to the grains. Wall grains are not integrated: the
    // top wall's share goes to the wall's resultant.
    const PorePressureModel& grid = *model_;
    const std::size_t nWall = g.count - g.freeCount;
    wallFx_.assign(nWall, 0.0);
    wallFz_.assign(nWall, 0.0);
    grid.addGrainForcesAtDeposit(view_, g.freeCount, g.count,
                                 GrainForcesOut{wallFx_.data(), wallFz_.data()});
    const double middle = 0.5 * (ctx.bottomZ + ctx.topZ);
    double onTopGrains = 0.0;
    for (std::size_t k = g.freeCount; k < g.count; ++k)
      if (g.z[k] > middle) onTopGrains += wallFz_[k - g.freeCount];
    if (substeps_ == 1) {
      grid.addGrainForcesAtDeposit(view_, 0, g.freeCount, GrainForcesOut{g.fx, g.fz});
    } else {  // held for the next steps, across reorderings of the grains
      fx_.assign(g.freeCount, 0.0);
      fz_.assign(g.freeCount, 0.0);
      grid.addGrainForcesAtDeposit(view_, 0, g.freeCount, GrainForcesOut{fx_.data(), fz_.data()});
      for (std::size_t k = 0; k < g.freeCount; ++k) {
        forceX_[g.id[k]] = fx_[k];
        forceZ_[g.id[k]] = fz_[k];
      }
    }
    topForce_ = model_->topWallForce() + onTopGrains;
    lastBottomZ_ = walls.zBottom;
    lastTopZ_ = walls.zTop;
    sinceUpdate_ = 0;
    noteCriteria();
  }

  // The frame's best plane and surface on `map`, and what crosses them (surface_traction.hpp).
  void writeTractions(io::RunWriter& wr, std::size_t k, const World& world,
                      const std::vector<double>& map) {
    const FluidGrid g = model_->grid();
    criteria_->evaluate(map, sigmaN_);
    const ContactForcesView contacts = world.contactForces();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto nx = static_cast<std::size_t>(g.nx);
    const int row = criteria_->planeRow();
    ContactTraction plane{nan, nan, 0};
    if (row >= 0) {
      const SurfaceLine line{g.dx(), std::vector<double>(nx, g.zCentre(row)), true};
      plane = contactTraction(line, contacts);
    }
    // The control: the plane through the middle row, wherever the pressure is.
    const SurfaceLine middle{g.dx(), std::vector<double>(nx, g.zCentre(g.nz / 2)), true};
    const ContactTraction control = contactTraction(middle, contacts);
    wr.writeRecord("middle_contact_normal", k, {{control.normal / sigmaN_}});
    wr.writeRecord("middle_contact_shear", k, {{control.shear / sigmaN_}});
    wr.writeRecord("planar_frame_row", k, {{row >= 0 ? static_cast<double>(row) : -1.0}});
    wr.writeRecord("planar_contact_normal", k, {{plane.normal / sigmaN_}});
    wr.writeRecord("planar_contact_shear", k, {{plane.shear / sigmaN_}});
    bool periodic = false;
    const std::vector<int> rows = criteria_->surfaceRows(&periodic);
    std::vector<double> rowValues(nx, -1.0);
    ContactTraction surface{nan, nan, 0};
    double drag = nan;
    if (rows.size() == nx) {
      SurfaceLine line{g.dx(), std::vector<double>(nx), periodic};
      std::vector<double> along(nx);
      for (std::size_t c = 0; c < nx; ++c) {
        rowValues[c] = rows[c];
        line.h[c] = g.zCentre(rows[c]);
        along[c] = map[g.index(rows[c], static_cast<int>(c))];
      }
      surface = contactTraction(line, contacts);
      drag = formDrag(line, along);
    }
    wr.writeRecord("surface_frame_rows", k, rowValues);
    wr.writeRecord("surface_contact_normal", k, {{surface.normal / sigmaN_}});
    wr.writeRecord("surface_contact_shear", k, {{surface.shear / sigmaN_}});
    wr.writeRecord("surface_form_drag", k, {{drag / sigmaN_}});
  }

  // The in-run criteria every criterion.interval fluid steps: their peaks since the last record.
  void noteCriteria() {
    if (!criteria_ || criterionInterval_ == 0 || ++sinceCriterion_ < criterionInterval_) return;
    sinceCriterion_ = 0;
    model_->pressureMap(criterionMap_);
    const auto best = criteria_->evaluate(criterionMap_, sigmaN_);
    for (std::size_t k = 0; k < best.size(); ++k) peak_[k] = std::max(peak_[k], best[k]);
  }

  void remember(const GrainView& g, const WallsState& walls) {
    for (std::size_t k = 0; k < g.count; ++k) {
      lastX_[g.id[k]] = g.x[k];
      lastZ_[g.id[k]] = g.z[k];
    }
    lastBottomZ_ = walls.zBottom;
    lastTopZ_ = walls.zTop;
  }

  // The fluid's view of the grains: radii reduced to the area inside [zBottom, zTop].
  void view(const GrainView& g, const WallsState& walls, const double* vx, const double* vz) {
    radius_.resize(g.count);
    for (std::size_t k = 0; k < g.count; ++k) radius_[k] = insideRadius(g.radius[k], g.z[k], walls);
    view_ = GrainsView{g.count, g.x, g.z, radius_.data(), vx, vz};
  }

  FluidOptions options_;
  World& world_;
  // In-run criteria (created with the run file's outputs).
  std::unique_ptr<InRunCriteria> criteria_;
  int criterionInterval_ = 0, criterionSlope_ = 1, sinceCriterion_ = 0;
  double sigmaN_ = 0.0;
  std::array<double, InRunCriteria::kCount> peak_ = lowestPeaks();
  std::vector<double> criterionMap_;
  static std::array<double, InRunCriteria::kCount> lowestPeaks() {
    std::array<double, InRunCriteria::kCount> a;
    a.fill(-std::numeric_limits<double>::infinity());
    return a;
  }
  double dt_ = 0.0, lx_ = 0.0;
  ModelChoice choice_;
  std::unique_ptr<PorePressureModel> model_;
  int substeps_ = 1, sinceUpdate_ = 0;
  bool grainForces_ = true;
  std::vector<double> radius_, fx_, fz_, velX_, velZ_, wallFx_, wallFz_;
  std::vector<double> lastX_, lastZ_, forceX_, forceZ_;  // by grain id
  double lastBottomZ_ = 0.0, lastTopZ_ = 0.0, topForce_ = 0.0;
  GrainsView view_;
};

}  // namespace

std::vector<std::string> sceneFluidProblems(const SceneDef& scene, bool scalesValid) {
  const FluidOptions o = fluidOptionsFromScene(scene);
  if (o.model == FluidModel::kNone) return {};
  std::vector<std::string> bad = o.problems();
  if (!bad.empty() || !scalesValid) return bad;
  // Before compaction: a dense 2D packing has a porosity of about 0.16-0.2.
  std::string message;
  const ContactScales scales = deriveScales(scene);
  if (!couplingStable(scene, o, scales, 0.18, scales.timeStep, &message)) {
    bad.push_back(message);
  } else if (o.substeps > 1 && !couplingStable(scene, o, scales, 0.18,
                                               10.0 * o.substeps * scales.timeStep, &message)) {
    bad.push_back("fluid.substeps = " + std::to_string(o.substeps) +
                  ": held fluid forces would be anti-damped (" + message +
                  " at 10 x substeps x dt); use fluid.substeps = 1");
  }
  return bad;
}

std::unique_ptr<FluidCoupling> makeWorldFluidStage(const SceneDef& scene, World& world) {
  const FluidOptions o = fluidOptionsFromScene(scene);
  if (o.model == FluidModel::kNone) return nullptr;
  o.validate();
  std::string message;
  if (!couplingStable(scene, o, world.scales(), world.diagnostics().porosity, world.timeStep(),
                      &message))
    throw InputError(message);
  return std::make_unique<WorldFluidStage>(scene, o, world);
}

void WorldFluidStage::addOutputs(RunFile& file, const World& world) {
  WorldFluidStage* s = this;
  io::RunWriter& w = file.writer();
  const FluidGrid g0 = s->model().grid();
  w.addDimension("z", static_cast<std::size_t>(g0.nz));
  w.addDimension("x", static_cast<std::size_t>(g0.nx));
  const auto var = [](const std::string& name, std::vector<std::string> dims,
                      const std::string& units, const std::string& longName) {
    io::VariableSpec v;
    v.name = name;
    v.dims = std::move(dims);
    v.units = units;
    v.longName = longName;
    return v;
  };
  io::VariableSpec x = var("x", {"x"}, "m", "pressure cell centre along the layer (periodic)");
  x.attributes = {{"axis", "X"}};
  x.fill = false;
  io::VariableSpec z = var("z", {"z"}, "m",
                           "pressure cell centre across the layer at the start of shear (the "
                           "cells stretch with the top wall; see fluid_layer_height)");
  z.attributes = {{"axis", "Z"}, {"positive", "up"}};
  z.fill = false;
  w.addVariable(x);
  w.addVariable(z);
  std::vector<double> xs(static_cast<std::size_t>(g0.nx)), zs(static_cast<std::size_t>(g0.nz));
  for (int i = 0; i < g0.nx; ++i) xs[static_cast<std::size_t>(i)] = g0.xCentre(i);
  for (int k = 0; k < g0.nz; ++k) zs[static_cast<std::size_t>(k)] = g0.zCentre(k);
  w.write("x", xs);
  w.write("z", zs);
  io::VariableSpec p =
      var("pore_pressure", {"frame", "z", "x"}, "Pa", "excess pore-fluid pressure at cell centres");
  p.attributes = {{"coordinates", "frame_time"}};
  w.addVariable(p);
  w.setVariableAttribute("pore_pressure", "sigma_n", world.scene().shear.normal_stress);
  io::VariableSpec phi = var("porosity_map", {"frame", "z", "x"}, "1",
                             "2D porosity 1 - deposited solid fraction at cell centres");
  phi.attributes = {{"coordinates", "frame_time"}};
  w.addVariable(phi);
  w.addVariable(var("fluid_layer_height", {"frame"}, "m", "height spanned by the pressure cells"));
  w.addVariable(var("p_mean", {"time"}, "Pa", "mean pore pressure over the layer"));
  w.addVariable(var("p_max", {"time"}, "Pa", "maximum pore pressure in the layer"));
  w.setAttribute("fluid_model", toString(s->model().kind()));
  w.setAttribute("fluid_choice", s->choice().reason);
  file.onSeries([s](io::RunWriter& wr, std::size_t k, const World&) {
    wr.writeRecord("p_mean", k, {{s->model().meanPressure()}});
    wr.writeRecord("p_max", k, {{s->model().maxPressure()}});
  });
  // The criteria at every record, and their peaks over the evaluations since the last one.
  criteria_ = std::make_unique<InRunCriteria>(static_cast<std::size_t>(g0.nz),
                                              static_cast<std::size_t>(g0.nx), g0.dz(), g0.dx(),
                                              criterionSlope_);
  for (std::size_t c = 0; c < InRunCriteria::kCount; ++c) {
    const std::string n = InRunCriteria::kSeries[c];
    if (c >= 2)
      w.addVariable(var(n, {"time"}, "Pa",
                        std::string("best ") + InRunCriteria::kNames[c] +
                            " average of the pressure map at the record (liqcrit criterion)"));
    w.addVariable(
        var(n + "_peak", {"time"}, "Pa",
            "maximum of " + n + " over the in-run evaluations since the previous record"));
  }
  w.setAttribute("criterion_interval", static_cast<long long>(criterionInterval_));
  w.setAttribute("criterion_slope", static_cast<long long>(criterionSlope_));
  file.onSeries([s](io::RunWriter& wr, std::size_t k, const World&) {
    s->model().pressureMap(s->criterionMap_);
    const auto now = s->criteria_->evaluate(s->criterionMap_, s->sigmaN_);
    for (std::size_t c = 0; c < now.size(); ++c) {
      const std::string n = InRunCriteria::kSeries[c];
      if (c >= 2) wr.writeRecord(n, k, {{now[c]}});
      wr.writeRecord(n + "_peak", k, {{std::max(now[c], s->peak_[c])}});
    }
    s->peak_ = lowestPeaks();
  });
  // Per frame, what crosses the best plane and the best surface (surface_traction.hpp).
  const auto rowVar = [&](const std::string& n, std::vector<std::string> dims,
                          const std::string& what) {
    io::VariableSpec v = var(n, std::move(dims), "1", what);
    v.type = io::VarType::kInt;
    v.integerFill = -1;
    v.attributes = {{"coordinates", "frame_time"}};
    w.addVariable(v);
  };
  const auto ratioVar = [&](const std::string& n, const std::string& what) {
    io::VariableSpec v = var(n, {"frame"}, "1", what + " over sigma_n");
    v.attributes = {{"coordinates", "frame_time"}};
    w.addVariable(v);
  };
  rowVar("planar_frame_row", {"frame"}, "pressure row of the best plane of the frame's map");
  rowVar("surface_frame_rows", {"frame", "x"},
         "pressure row of the best surface (slope criterion_slope) of the frame's map, by column");
  ratioVar("planar_contact_normal", "contact-force normal traction across the best plane");
  ratioVar("planar_contact_shear", "contact-force shear traction across the best plane");
  ratioVar("surface_contact_normal", "contact-force normal traction across the best surface");
  ratioVar("surface_contact_shear", "contact-force shear traction across the best surface");
  ratioVar("middle_contact_normal",
           "contact-force normal traction across the plane through the middle pressure row");
  ratioVar("middle_contact_shear",
           "contact-force shear traction across the plane through the middle pressure row");
  ratioVar("surface_form_drag", "pressure form drag (1/L) integral of P dz along the best surface");
  file.onFrame([s](io::RunWriter& wr, std::size_t k, const World& now) {
    std::vector<double> map;
    s->model().pressureMap(map);
    wr.writeRecord("pore_pressure", k, map);
    s->writeTractions(wr, k, now, map);
    s->model().porosityMap(s->grains(), map);
    wr.writeRecord("porosity_map", k, map);
    wr.writeRecord("fluid_layer_height", k, {{s->model().grid().height()}});
  });
}

}  // namespace liqcrit::sim::fluid
