// The contact network's weakest surface in a run (world_fluid_stage.hpp): searched at every
// series record, and every criterion.contact_interval fluid steps between them for its low, over
// the in-run criterion's family of surfaces (slope criterion.slope, closing across the periodic
// x) on the rows of the current pressure grid. Written over sigma_n as contact_weakest_normal
// and contact_weakest_normal_low, with the rows as contact_weakest_rows. The search is
// output/contact_surface.cpp; docs/validation.md ("The contact truth") says what it checks.
#include <algorithm>
#include <limits>

#include "world_fluid_stage.hpp"

namespace liqcrit::sim::fluid {

WeakestContactSurface WorldFluidStage::weakestContact(const World& world) const {
  const FluidGrid& g = model_->grid();
  ContactSurfaceFamily f;
  f.columns = static_cast<std::size_t>(g.nx);
  f.dx = g.dx();
  f.slope = criterionSlope_;
  for (int k = 0; k < g.nz; ++k) f.levels.push_back(g.zCentre(k));
  return weakestContactSurface(f, world.contactForces());
}

void WorldFluidStage::noteContactSurface() {
  if (!contactSurface_ || contactInterval_ == 0 || ++sinceContact_ < contactInterval_) return;
  sinceContact_ = 0;
  contactLow_ = std::min(contactLow_, weakestContact(world_).normal);
}

void WorldFluidStage::addContactOutputs(RunFile& file) {
  if (!contactSurface_) return;
  io::RunWriter& w = file.writer();
  const auto var = [](std::string name, std::vector<std::string> dims, std::string longName) {
    return io::doubleVariable(std::move(name), std::move(dims), "1", std::move(longName));
  };
  w.addVariable(var("contact_weakest_normal", {"time"},
                    "least contact-force normal traction over the in-run criterion's surfaces "
                    "(slope criterion_slope) at the record, over sigma_n"));
  w.addVariable(var("contact_weakest_normal_low", {"time"},
                    "minimum of contact_weakest_normal over the searches since the previous "
                    "record (every criterion_contact_interval fluid steps and at the record)"));
  io::VariableSpec rows = var("contact_weakest_rows", {"time", "x"},
                              "pressure row of the weakest contact surface at the record, by "
                              "column");
  rows.type = io::VarType::kInt;
  rows.integerFill = -1;
  w.addVariable(rows);
  w.setAttribute("criterion_contact_interval", static_cast<long long>(contactInterval_));
  WorldFluidStage* s = this;
  file.onSeries([s](io::RunWriter& wr, std::size_t k, const World& world) {
    const WeakestContactSurface now = s->weakestContact(world);
    const double low = std::min(now.normal, s->contactLow_);
    wr.writeRecord("contact_weakest_normal", k, {{now.normal / s->sigmaN_}});
    wr.writeRecord("contact_weakest_normal_low", k, {{low / s->sigmaN_}});
    std::vector<double> r(static_cast<std::size_t>(s->model().grid().nx), -1.0);
    for (std::size_t c = 0; c < now.rows.size() && c < r.size(); ++c) r[c] = now.rows[c];
    wr.writeRecord("contact_weakest_rows", k, r);
    s->contactLow_ = std::numeric_limits<double>::infinity();
  });
}

}  // namespace liqcrit::sim::fluid
