// The fluid stage's cavitation outputs (cavitation.hpp), written at every record whether or not
// the floor is imposed: the lowest pressure p_min (Pa), the share of cells at or below the floor
// P_cav = fluid.cavitation_pressure - fluid.ambient_pressure (with the floor off: the cells the
// floor would hold), and the vapour the floor has opened over the layer's area (0 when off);
// the ambient pressure and the floor as attributes. Computed only on the record steps.
#include <string>
#include <vector>

#include "liqcrit/sim/fluid/cavitation.hpp"
#include "world_fluid_stage.hpp"

namespace liqcrit::sim::fluid {

void WorldFluidStage::addCavitationOutputs(RunFile& file) {
  WorldFluidStage* s = this;
  io::RunWriter& w = file.writer();
  const auto var = [&](const std::string& name, const std::string& units,
                       const std::string& longName) {
    io::VariableSpec v;
    v.name = name;
    v.dims = {"time"};
    v.units = units;
    v.longName = longName;
    w.addVariable(v);
  };
  var("p_min", "Pa", "minimum pore pressure in the layer (gauge, about ambient_pressure)");
  var("cavitation_fraction", "1",
      "share of the pressure cells at or below the cavitation floor cavitation_floor (with "
      "cavitation = off: the cells a floor would hold)");
  var("vapour_fraction", "1",
      "vapour area opened by the cavitation floor over the layer's area (0 with cavitation = off)");
  w.setAttribute("ambient_pressure", options_.ambientPressure);
  w.setAttribute("cavitation", std::string(options_.cavitation ? "on" : "off"));
  w.setAttribute("cavitation_pressure", options_.cavitationPressure);
  w.setAttribute("cavitation_floor", options_.cavitationFloor());
  file.onSeries([s](io::RunWriter& wr, std::size_t k, const World&) {
    const PorePressureModel& m = s->model();
    std::vector<double> map;
    m.pressureMap(map);
    wr.writeRecord("p_min", k, {{m.minPressure()}});
    wr.writeRecord("cavitation_fraction", k,
                   {{shareAtOrBelow(map, s->options_.cavitationFloor())}});
    const FluidGrid& g = m.grid();
    wr.writeRecord("vapour_fraction", k, {{m.vapourArea() / (g.lx * g.height())}});
  });
}

}  // namespace liqcrit::sim::fluid
