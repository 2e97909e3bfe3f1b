// The fluid stage's run-file outputs (world_fluid_stage.hpp, run_file.hpp): the pressure grid's
// coordinates, the per-frame pressure and porosity maps and layer height, the per-record mean
// and maximum pressure, the in-run criteria at each record with their peaks since the last one,
// and the per-frame tractions (stage_tractions.cpp). Each writer runs only on the records and
// frames that write it.
#include <algorithm>

#include "liqcrit/io/results_writer.hpp"
#include "liqcrit/io/run_reader.hpp"
#include "world_fluid_stage.hpp"

namespace liqcrit::sim::fluid {

void WorldFluidStage::addOutputs(RunFile& file, const World& world) {
  WorldFluidStage* s = this;
  io::RunWriter& w = file.writer();
  const FluidGrid g0 = s->model().grid();
  w.addDimension("z", static_cast<std::size_t>(g0.nz));
  w.addDimension("x", static_cast<std::size_t>(g0.nx));
  const auto var = io::doubleVariable;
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
  // What coarse-graining `model` inverts (run_reader.hpp checkModelDiscretisation).
  if (s->model().kind() == FluidModel::kGrid)
    w.setAttribute("fluid_discretisation", std::string(io::kFluidDiscretisation));
  w.setAttribute("fluid_choice", s->choice().reason);
  file.onSeries([s](io::RunWriter& wr, std::size_t k, const World&) {
    wr.writeRecord("p_mean", k, {{s->model().meanPressure()}});
    wr.writeRecord("p_max", k, {{s->model().maxPressure()}});
  });
  // The criteria at every record, and their peaks over the evaluations since the last one.
  criteria_ = std::make_unique<InRunCriteria>(static_cast<std::size_t>(g0.nz),
                                              static_cast<std::size_t>(g0.nx), g0.dz(), g0.dx(),
                                              criterionSlope_, criterionCoarseGrain_);
  for (std::size_t c = 0; c < InRunCriteria::kCount; ++c) {
    const std::string n = InRunCriteria::series()[c];
    if (!InRunCriteria::fluidWritesValue(c))
      w.addVariable(var(n, {"time"}, "Pa",
                        std::string("best ") + InRunCriteria::names()[c] +
                            " average of the pressure map at the record (liqcrit criterion)"));
    w.addVariable(
        var(n + "_peak", {"time"}, "Pa",
            "maximum of " + n + " over the in-run evaluations since the previous record"));
  }
  w.setAttribute("criterion_interval", static_cast<long long>(criterionInterval_));
  w.setAttribute("criterion_slope", static_cast<long long>(criterionSlope_));
  // The scale the in-run criteria read the map at (validate states it; docs/physics.md 3.7).
  io::setCoarseGrainAttributes(w, "criterion_coarse_grain", criterionCoarseGrain_);
  file.onSeries([s](io::RunWriter& wr, std::size_t k, const World&) {
    s->model().pressureMap(s->criterionMap_);
    const auto now = s->criteria_->evaluate(s->criterionMap_, s->sigmaN_);
    for (std::size_t c = 0; c < now.size(); ++c) {
      const std::string& n = InRunCriteria::series()[c];
      if (!InRunCriteria::fluidWritesValue(c)) wr.writeRecord(n, k, {{now[c]}});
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
  s->addContactOutputs(file);
  s->addCavitationOutputs(file);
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
