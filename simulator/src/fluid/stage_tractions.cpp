// The tractions written with every frame (world_fluid_stage.hpp): on the frame's pressure map,
// the best plane and the best surface of the in-run criteria, the contact-force traction across
// them and across the plane through the middle row (the control), and the pressure form drag
// along the surface, all over sigma_n (the terms are in output/surface_traction.cpp).
#include <limits>

#include "../output/surface_traction.hpp"
#include "world_fluid_stage.hpp"

namespace liqcrit::sim::fluid {

void WorldFluidStage::writeTractions(io::RunWriter& wr, std::size_t k, const World& world,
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

}  // namespace liqcrit::sim::fluid
