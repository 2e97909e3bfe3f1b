#include "liqcrit/sim/run_file.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "liqcrit/sim/checkpoint.hpp"

namespace liqcrit::sim {

namespace {

struct SeriesVar {
  const char* name;
  const char* units;
  const char* longName;
  double SeriesRecord::*field;
};

const SeriesVar kSeries[] = {
    {"mu_a", "1", "apparent friction: shear stress on the top wall / applied sigma_n",
     &SeriesRecord::mu_a},
    {"shear_stress", "Pa", "shear force on the top wall per length, averaged over the interval",
     &SeriesRecord::shear_stress},
    {"normal_stress", "Pa", "measured normal force on the top wall per length, averaged",
     &SeriesRecord::normal_stress},
    {"wall_height", "m", "distance between the wall centre lines", &SeriesRecord::wall_height},
    {"porosity", "1", "2D porosity: 1 - solid area fraction between the walls",
     &SeriesRecord::porosity},
    {"volumetric_strain", "1", "(H - H0) / H0, positive for dilation",
     &SeriesRecord::volumetric_strain},
    {"kinetic_energy", "J m-1", "kinetic energy of the free grains per unit depth",
     &SeriesRecord::kinetic_energy},
    {"coordination_number", "1", "contacts per free grain", &SeriesRecord::coordination_number},
    {"upper_momentum_x", "kg s-1",
     "x-momentum of the free grains above the walls' mid-height, per unit depth",
     &SeriesRecord::upper_momentum_x},
};

struct FrameVar {
  const char* name;
  const char* units;
  const char* longName;
  std::vector<double> GrainSnapshot::*field;
};

const FrameVar kFrame[] = {
    {"grain_x", "m", "grain centre x (wrapped into [0, lx))", &GrainSnapshot::x},
    {"grain_z", "m", "grain centre z", &GrainSnapshot::z},
    {"grain_vx", "m s-1", "grain velocity x", &GrainSnapshot::vx},
    {"grain_vz", "m s-1", "grain velocity z", &GrainSnapshot::vz},
    {"grain_spin", "rad s-1", "grain angular velocity (counter-clockwise)", &GrainSnapshot::spin},
    {"grain_angle", "rad", "grain rotation since generation", &GrainSnapshot::angle},
    {"grain_contact_force", "N m-1", "sum of contact force magnitudes on the grain",
     &GrainSnapshot::contactForce},
};

io::VariableSpec spec(const std::string& name, std::vector<std::string> dims,
                      const std::string& units, const std::string& longName,
                      const std::string& standardName = "",
                      std::vector<std::pair<std::string, std::string>> attributes = {}) {
  io::VariableSpec s;
  s.name = name;
  s.dims = std::move(dims);
  s.units = units;
  s.longName = longName;
  s.standardName = standardName;
  s.attributes = std::move(attributes);
  return s;
}

}  // namespace

std::string makeRunId(const std::string& path, const std::string& sceneText) {
  std::error_code ec;
  const std::string where = std::filesystem::absolute(path, ec).string();
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  const std::string key = sceneText + '\n' + where + '\n' +
                          std::to_string(std::chrono::nanoseconds(now).count()) + '\n' +
                          std::to_string(static_cast<long long>(::getpid()));
  char id[17];
  std::snprintf(id, sizeof id, "%016llx",
                static_cast<unsigned long long>(checkpointChecksum(key.data(), key.size())));
  return id;
}

RunFile::RunFile(const std::string& path, const World& world, const std::string& sceneText,
                 const std::string& runId)
    : writer_(std::make_unique<io::RunWriter>(path, "run")),
      runId_(runId.empty() ? makeRunId(path, sceneText) : runId) {
  io::RunWriter& w = *writer_;
  const std::size_t n = world.grainCount();
  w.addDimension("time", 0);
  w.addDimension("frame", 0);
  w.addDimension("grain", n);
  io::VariableSpec time =
      spec("time", {"time"}, "s", "time since the start of shear", "time", {{"axis", "T"}});
  time.fill = false;  // CF: coordinate variables have no missing values
  w.addVariable(time);
  for (const SeriesVar& v : kSeries) w.addVariable(spec(v.name, {"time"}, v.units, v.longName));
  io::VariableSpec frameTime =
      spec("frame_time", {"frame"}, "s", "time of the snapshot since the start of shear");
  frameTime.fill = false;
  w.addVariable(frameTime);
  grainSnapshots_ = world.scene().output.grain_snapshots;
  for (const FrameVar& v : kFrame) {
    if (!grainSnapshots_) break;
    io::VariableSpec s =
        spec(v.name, {"frame", "grain"}, v.units, v.longName, "", {{"coordinates", "frame_time"}});
    s.type = io::VarType::kFloat;
    w.addVariable(s);
  }
  w.addVariable(spec("grain_radius", {"grain"}, "m", "grain radius"));
  io::VariableSpec kind = spec("grain_kind", {"grain"}, "1", "0 free, 1 bottom wall, 2 top wall",
                               "", {{"flag_meanings", "free bottom_wall top_wall"}});
  kind.type = io::VarType::kByte;
  kind.fill = false;
  w.addVariable(kind);
  w.setAttribute("title", std::string("liqcrit simulate: 2D sheared granular layer"));
  w.setAttribute("source", std::string("liqcrit simulate"));
  w.setAttribute("time_step", world.timeStep());
  w.setAttribute("grain_count", static_cast<long long>(n));
  w.setAttribute("free_grain_count", static_cast<long long>(world.freeGrainCount()));
  w.setAttribute("seed", static_cast<long long>(world.scene().seed));
  w.setAttribute("sigma_n", world.scene().shear.normal_stress);
  w.setAttribute("lx", world.lx());
  // The walls' grip (docs/simulator.md "Walls"): the free-wall contacts' friction coefficient
  // (walls.friction, or contact.friction when unset) and the glued grains' diameter (m; 0:
  // drawn like the free grains).
  const SceneDef& sc = world.scene();
  w.setAttribute("wall_friction", sc.walls.friction ? *sc.walls.friction : sc.contact.friction);
  w.setAttribute("wall_grain_diameter", sc.walls.grain_diameter);
  w.setAttribute("periodic", std::string("yes"));  // the layer wraps around in x (docs/io.md)
  w.setAttribute("scene", sceneText);
  w.setAttribute("run_id", runId_);
  const GrainSnapshot snap = world.snapshot();
  w.write("grain_radius", snap.radius);
  const std::vector<double> kinds(snap.kind.begin(), snap.kind.end());
  w.write("grain_kind", kinds);
  w.sync();
}

void RunFile::series(const World& world, const SeriesRecord& r) {
  io::RunWriter& w = *writer_;
  const std::size_t k = seriesCount_;
  w.writeRecord("time", k, {{r.time}});
  for (const SeriesVar& v : kSeries) w.writeRecord(v.name, k, {{r.*(v.field)}});
  for (const Hook& h : seriesHooks_) h(w, k, world);
  w.sync();
  ++seriesCount_;
}

void RunFile::frame(World& world, double time) {
  io::RunWriter& w = *writer_;
  const std::size_t k = frameCount_;
  w.writeRecord("frame_time", k, {{time}});
  if (grainSnapshots_) {
    const GrainSnapshot snap = world.snapshot();
    for (const FrameVar& v : kFrame) w.writeRecord(v.name, k, snap.*(v.field));
  }
  for (const Hook& h : frameHooks_) h(w, k, world);
  w.sync();
  ++frameCount_;
}

}  // namespace liqcrit::sim
