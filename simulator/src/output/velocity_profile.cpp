// The velocity profile across the layer, the walls' slip and the shear rates
// (liqcrit/sim/velocity_profile.hpp: the bands, the no-slip reference and the definitions).
// Sampled only at the series records; written only at the frames and records.
#include "liqcrit/sim/velocity_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "../world_state.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/run_writer.hpp"
#include "liqcrit/sim/checkpoint.hpp"
#include "liqcrit/sim/inertial_number.hpp"
#include "liqcrit/sim/run_file.hpp"

namespace liqcrit::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mean radius of the grains [begin, end) (0 when none).
double meanRadius(const std::vector<double>& radius, std::size_t begin, std::size_t end) {
  if (end <= begin) return 0.0;
  double sum = 0.0;
  for (std::size_t k = begin; k < end; ++k) sum += radius[k];
  return sum / static_cast<double>(end - begin);
}

std::vector<double> bandEdges(const World& world, double h0) {
  const World::State& s = world.state();
  const double rb = meanRadius(s.g.radius, s.nFree, s.nFree + s.nBottom);
  const double rt = meanRadius(s.g.radius, s.nFree + s.nBottom, s.nFree + s.nBottom + s.nTop);
  const double lo = rb / h0, hi = 1.0 - rt / h0;
  const double gap = (hi - lo) * h0;
  const long n = std::max(3L, std::lround(gap / s.scene.grains.diameter_mean));
  std::vector<double> e(static_cast<std::size_t>(n) + 1);
  for (long k = 0; k <= n; ++k)
    e[static_cast<std::size_t>(k)] =
        lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(n);
  return e;
}

}  // namespace

void ProfileSums::reset(std::size_t bands) {
  vx.assign(bands, 0.0);
  s.assign(bands, 0.0);
  count.assign(bands, 0.0);
  heightSum = 0.0;
  samples = 0;
}

void ProfileSums::add(const ProfileSums& o) {
  for (std::size_t k = 0; k < vx.size(); ++k) {
    vx[k] += o.vx[k];
    s[k] += o.s[k];
    count[k] += o.count[k];
  }
  heightSum += o.heightSum;
  samples += o.samples;
}

ProfileMean meanOf(const ProfileSums& sums) {
  ProfileMean m;
  m.vx.assign(sums.vx.size(), kNaN);
  m.s.assign(sums.vx.size(), kNaN);
  for (std::size_t k = 0; k < sums.vx.size(); ++k) {
    if (sums.count[k] <= 0.0) continue;
    m.vx[k] = sums.vx[k] / sums.count[k];
    m.s[k] = sums.s[k] / sums.count[k];
  }
  if (sums.samples) m.wallHeight = sums.heightSum / static_cast<double>(sums.samples);
  return m;
}

ProfileSummary summarise(const ProfileMean& m, double velocity) {
  ProfileSummary r;
  const std::size_t n = m.vx.size();
  const double h = m.wallHeight;
  if (n < 3 || !(h > 0.0) || velocity == 0.0) return r;
  r.shearRateNominal = velocity / h;
  r.slipBottom = m.vx[0] / (velocity * m.s[0]);
  r.slipTop = (velocity - m.vx[n - 1]) / (velocity * (1.0 - m.s[n - 1]));
  r.shearRateBottom = (m.vx[1] - m.vx[0]) / ((m.s[1] - m.s[0]) * h);
  r.shearRateTop = (m.vx[n - 1] - m.vx[n - 2]) / ((m.s[n - 1] - m.s[n - 2]) * h);
  // Bulk: least squares over the bands whose centre index lies in the middle half of the gap.
  double sz = 0.0, sv = 0.0, szz = 0.0, szv = 0.0, c = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double f = (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    if (f < 0.25 || f > 0.75 || !std::isfinite(m.vx[k])) continue;
    const double z = m.s[k] * h, v = m.vx[k];
    sz += z;
    sv += v;
    szz += z * z;
    szv += z * v;
    c += 1.0;
  }
  const double den = c * szz - sz * sz;
  if (c >= 2.0 && den > 0.0) {
    r.shearRateBulk = (c * szv - sz * sv) / den;
    // The bulk line v_B(z) = a + gamma z (z from the bottom centre line) at the centre lines.
    const double a = (sv - r.shearRateBulk * sz) / c;
    if (r.shearRateBulk != 0.0) {
      r.slipLengthBottom = a / r.shearRateBulk;
      r.slipLengthTop = (velocity - (a + r.shearRateBulk * h)) / r.shearRateBulk;
    }
  }
  return r;
}

VelocityProfile::VelocityProfile(const World& world, double wallHeight0)
    : VelocityProfile(bandEdges(world, wallHeight0)) {}

VelocityProfile::VelocityProfile(std::vector<double> edges) : edges_(std::move(edges)) {
  if (edges_.size() < 4 || !std::is_sorted(edges_.begin(), edges_.end()))
    throw std::invalid_argument("VelocityProfile: at least 3 bands with increasing edges");
  for (std::size_t k = 0; k + 1 < edges_.size(); ++k)
    centres_.push_back(0.5 * (edges_[k] + edges_[k + 1]));
  last_.reset(bands());
  interval_.reset(bands());
  run_.reset(bands());
}

std::size_t VelocityProfile::bandOf(double s) const {
  const auto it = std::upper_bound(edges_.begin() + 1, edges_.end() - 1, s);
  return static_cast<std::size_t>(it - (edges_.begin() + 1));
}

void VelocityProfile::sample(std::size_t n, const double* z, const double* vx, double zb, double zt,
                             bool intoRun) {
  last_.reset(bands());
  const double h = zt - zb;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = (z[i] - zb) / h;
    const std::size_t b = bandOf(s);
    last_.vx[b] += vx[i];
    last_.s[b] += s;
    last_.count[b] += 1.0;
  }
  last_.heightSum = h;
  last_.samples = 1;
  interval_.add(last_);
  if (intoRun) run_.add(last_);
}

void VelocityProfile::sample(const World& world, bool intoRun) {
  const World::State& s = world.state();
  sample(s.nFree, s.g.z.data(), s.g.vx.data(), s.bottomZ, s.top.z, intoRun);
}

ProfileSums VelocityProfile::takeInterval() {
  ProfileSums out = interval_;
  interval_.reset(bands());
  return out;
}

namespace {

void saveSums(CheckpointWriter& out, const std::string& name, const ProfileSums& s) {
  out.put(name + "_vx", s.vx);
  out.put(name + "_s", s.s);
  out.put(name + "_count", s.count);
  out.put(name + "_height", s.heightSum);
  out.put(name + "_samples", static_cast<std::uint64_t>(s.samples));
}

void loadSums(CheckpointReader& in, const std::string& name, ProfileSums& s) {
  const std::size_t bands = s.vx.size();
  in.get(name + "_vx", s.vx);
  in.get(name + "_s", s.s);
  in.get(name + "_count", s.count);
  if (s.vx.size() != bands || s.s.size() != bands || s.count.size() != bands)
    throw InputError("checkpoint " + in.path() + ": block " + name + ": " +
                     std::to_string(s.vx.size()) + " bands, not this run's " +
                     std::to_string(bands));
  in.get(name + "_height", s.heightSum);
  std::uint64_t samples = 0;
  in.get(name + "_samples", samples);
  s.samples = static_cast<std::size_t>(samples);
}

}  // namespace

void VelocityProfile::save(CheckpointWriter& out) const {
  saveSums(out, "profile_interval", interval_);
  saveSums(out, "profile_run", run_);
}

void VelocityProfile::load(CheckpointReader& in) {
  if (in.atEnd()) return;
  loadSums(in, "profile_interval", interval_);
  loadSums(in, "profile_run", run_);
}

void addProfileOutputs(RunFile& file, VelocityProfile& profile, const World& world) {
  io::RunWriter& w = file.writer();
  const auto var = io::doubleVariable;
  w.addDimension("profile_z", profile.bands());
  io::VariableSpec z = var("profile_z", {"profile_z"}, "1",
                           "velocity profile band centre: (z - z_bottom) / (z_top - z_bottom), "
                           "z_bottom and z_top the wall centre lines (bands of about one mean "
                           "diameter between the walls' inner surfaces, fixed in this coordinate)");
  z.attributes = {{"positive", "up"}};
  z.fill = false;
  w.addVariable(z);
  w.write("profile_z", profile.centres());
  io::VariableSpec v =
      var("velocity_profile", {"frame", "profile_z"}, "m s-1",
          "free grains' mean x-velocity per band, over the series records since the previous "
          "frame (NaN: no grain)");
  v.attributes = {{"coordinates", "frame_time"},
                  {"no_slip_profile", "shear.velocity * profile_z (linear between the walls)"}};
  w.addVariable(v);
  w.addVariable(var("wall_slip_bottom", {"frame"}, "1",
                    "first free row's mean x-velocity over its no-slip value V s (1: no slip), "
                    "over the records since the previous frame"));
  w.addVariable(var("wall_slip_top", {"frame"}, "1",
                    "(V - the last free row's mean x-velocity) over its no-slip value V (1 - s) "
                    "(1: no slip), over the records since the previous frame"));
  w.addVariable(var("inertial_number", {"time"}, "1",
                    "bulk inertial number gamma_dot d_mean sqrt(rho_s / sigma_n), gamma_dot the "
                    "slope of the record's velocity profile over the middle half of the layer"));
  const SceneDef& scene = world.scene();
  const double velocity = scene.shear.velocity, d = scene.grains.diameter_mean;
  const double rho = scene.grains.density, sigma = scene.shear.normal_stress;
  VelocityProfile* p = &profile;
  file.onSeries([p, velocity, d, rho, sigma](io::RunWriter& wr, std::size_t k, const World&) {
    const ProfileSummary s = summarise(meanOf(p->last()), velocity);
    wr.writeRecord("inertial_number", k, {{inertialNumber(s.shearRateBulk, d, rho, sigma)}});
  });
  file.onFrame([p, velocity](io::RunWriter& wr, std::size_t k, const World&) {
    const ProfileMean m = meanOf(p->takeInterval());
    const ProfileSummary s = summarise(m, velocity);
    wr.writeRecord("velocity_profile", k, m.vx);
    wr.writeRecord("wall_slip_bottom", k, {{s.slipBottom}});
    wr.writeRecord("wall_slip_top", k, {{s.slipTop}});
  });
}

void writeProfileAttributes(io::RunWriter& w, const ProfileSummary& s, const World& world,
                            std::size_t samples) {
  const SceneDef& scene = world.scene();
  const double d = scene.grains.diameter_mean, rho = scene.grains.density;
  const double sigma = scene.shear.normal_stress;
  const auto inertial = [&](double rate) { return inertialNumber(rate, d, rho, sigma); };
  w.setAttribute("wall_slip_bottom", s.slipBottom);
  w.setAttribute("wall_slip_top", s.slipTop);
  w.setAttribute("inertial_number_bulk", inertial(s.shearRateBulk));
  w.setAttribute("inertial_number_bottom", inertial(s.shearRateBottom));
  w.setAttribute("inertial_number_top", inertial(s.shearRateTop));
  w.setAttribute("inertial_number_nominal", inertial(s.shearRateNominal));
  w.setAttribute("wall_slip_length_bottom", s.slipLengthBottom);
  w.setAttribute("wall_slip_length_top", s.slipLengthTop);
  w.setAttribute("profile_samples", static_cast<long long>(samples));
  w.setAttribute("profile_window",
                 std::string("the series records of the second half of the shear"));
}

}  // namespace liqcrit::sim
