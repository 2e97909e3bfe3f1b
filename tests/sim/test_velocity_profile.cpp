// The velocity profile across the layer (liqcrit/sim/velocity_profile.hpp), the walls' slip and
// the inertial number (liqcrit/sim/inertial_number.hpp): the formula against a hand value, the
// banding against a direct count, the summary on profiles whose slip is known, and the run file's
// profile outputs.
#include <gtest/gtest.h>
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "dem_support.hpp"
#include "liqcrit/rng.hpp"
#include "liqcrit/sim/inertial_number.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/run_file.hpp"
#include "liqcrit/sim/velocity_profile.hpp"
#include "liqcrit/sim/world.hpp"
#include "scratch_file.hpp"
#include "tolerances.hpp"

namespace liqcrit::sim {
namespace {

namespace tol = liqcrit::test;

// I = gamma_dot d sqrt(rho / sigma_n): 10 1/s, 1 mm, 2650 kg/m^3, 2.4 MPa by hand:
// 2650 / 2.4e6 = 1.1041667e-3, its root 0.03322900, times 1e-2 = 3.322900e-4.
TEST(InertialNumber, MatchesAHandValue) {
  EXPECT_TRUE(tol::relClose(inertialNumber(10.0, 1e-3, 2650.0, 2.4e6), 3.322900e-4, 1e-6));
  // The shear rate's sign does not matter; I scales with it and with 1 / sqrt(sigma_n).
  EXPECT_DOUBLE_EQ(inertialNumber(-10.0, 1e-3, 2650.0, 2.4e6),
                   inertialNumber(10.0, 1e-3, 2650.0, 2.4e6));
  EXPECT_TRUE(tol::relClose(inertialNumber(10.0, 1e-3, 2650.0, 4 * 2.4e6),
                            0.5 * inertialNumber(10.0, 1e-3, 2650.0, 2.4e6), tol::kExactRel));
}

// The banding against a direct count of random grains in each band (its own loop here).
TEST(VelocityProfile, BandMeansMatchADirectCount) {
  const std::vector<double> edges = {0.02, 0.2, 0.5, 0.7, 0.98};
  VelocityProfile p(edges);
  Rng rng(7, 1);
  const double zb = 0.001, zt = 0.051;
  std::vector<double> z(500), vx(500);
  for (std::size_t i = 0; i < z.size(); ++i) {
    z[i] = zb + (zt - zb) * rng.uniform();  // also below the first edge and above the last
    vx[i] = rng.normal();
  }
  p.sample(z.size(), z.data(), vx.data(), zb, zt, true);
  p.sample(z.size(), z.data(), vx.data(), zb, zt, false);
  const ProfileMean m = meanOf(p.takeInterval());
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    double sum = 0.0, n = 0.0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      const double s = (z[i] - zb) / (zt - zb);
      const bool in = (b == 0 || s >= edges[b]) && (b + 2 == edges.size() || s < edges[b + 1]);
      if (in) {
        sum += vx[i];
        n += 1.0;
      }
    }
    ASSERT_GT(n, 0.0);
    EXPECT_TRUE(tol::relClose(m.vx[b], sum / n, tol::kExactRel)) << b;
  }
  EXPECT_EQ(p.run().samples, 1u);
  EXPECT_EQ(p.takeInterval().samples, 0u);  // taken: the interval starts again
}

ProfileMean linearProfile(double velocity, double h, double slipSpeed) {
  // 10 bands over s in [0.02, 0.98]; the grains at the band centres move at V s, the first and
  // last rows `slipSpeed` faster (slower) than that.
  ProfileMean m;
  m.wallHeight = h;
  for (int k = 0; k < 10; ++k) {
    const double s = 0.02 + 0.96 * (k + 0.5) / 10.0;
    m.s.push_back(s);
    m.vx.push_back(velocity * s);
  }
  m.vx.front() += slipSpeed;
  m.vx.back() -= slipSpeed;
  return m;
}

TEST(VelocityProfile, SummaryOfKnownProfiles) {
  const double v = 0.76, h = 0.068;
  const ProfileSummary none = summarise(linearProfile(v, h, 0.0), v);
  EXPECT_TRUE(tol::relClose(none.slipBottom, 1.0, tol::kExactRel));
  EXPECT_TRUE(tol::relClose(none.slipTop, 1.0, tol::kExactRel));
  EXPECT_TRUE(tol::relClose(none.shearRateBulk, v / h, tol::kExactRel));
  EXPECT_TRUE(tol::relClose(none.shearRateBottom, v / h, tol::kExactRel));
  EXPECT_TRUE(tol::relClose(none.shearRateNominal, v / h, tol::kExactRel));
  // The first band's centre sits at s = 0.068: no slip gives 0.0517 m/s; 0.05 m/s more is
  // a slip of (0.0517 + 0.05) / 0.0517.
  const ProfileSummary slips = summarise(linearProfile(v, h, 0.05), v);
  const double s0 = 0.02 + 0.96 * 0.05;
  EXPECT_TRUE(tol::relClose(slips.slipBottom, (v * s0 + 0.05) / (v * s0), tol::kExactRel));
  EXPECT_TRUE(tol::relClose(slips.slipTop, (v * s0 + 0.05) / (v * s0), tol::kExactRel));
  EXPECT_TRUE(tol::relClose(slips.shearRateBulk, v / h, tol::kExactRel));  // bulk unmoved
  EXPECT_LT(slips.shearRateBottom, v / h);
}

// Slip lengths from the bulk line: 0 for the no-slip line; for a layer that slides u along each
// wall (every band at u + gamma' z, gamma' = (V - 2u) / H) both are u / gamma'; a layer whose
// bottom rows move with the bottom wall (v = 0 below z_h, then linear to V at H) has
// b_bottom = -z_h (the bulk's no-slip plane lies z_h inside the layer) and b_top = 0.
TEST(VelocityProfile, SlipLengthsOfKnownProfiles) {
  const double v = 0.76, h = 0.068;
  const ProfileSummary none = summarise(linearProfile(v, h, 0.0), v);
  EXPECT_NEAR(none.slipLengthBottom, 0.0, tol::kExactRel * h);
  EXPECT_NEAR(none.slipLengthTop, 0.0, tol::kExactRel * h);
  const double u = 0.1, rate = (v - 2.0 * u) / h;
  ProfileMean sliding = linearProfile(v, h, 0.0);
  for (std::size_t k = 0; k < sliding.vx.size(); ++k) sliding.vx[k] = u + rate * sliding.s[k] * h;
  const ProfileSummary slides = summarise(sliding, v);
  EXPECT_TRUE(tol::relClose(slides.slipLengthBottom, u / rate, tol::kExactRel));
  EXPECT_TRUE(tol::relClose(slides.slipLengthTop, u / rate, tol::kExactRel));
  EXPECT_GT(slides.slipBottom, 1.0);
  const double zh = 0.1 * h;
  ProfileMean held = linearProfile(v, h, 0.0);
  for (std::size_t k = 0; k < held.vx.size(); ++k)
    held.vx[k] = std::max(0.0, v * (held.s[k] * h - zh) / (h - zh));
  const ProfileSummary holds = summarise(held, v);
  EXPECT_TRUE(tol::relClose(holds.slipLengthBottom, -zh, tol::kExactRel));
  EXPECT_NEAR(holds.slipLengthTop, 0.0, tol::kExactRel * h);
}

// A short sheared small layer with the profile sampled at each record, as `simulate` does:
// the run file carries velocity_profile(frame, profile_z), the walls' slip per frame and
// inertial_number over time, finite once the profile has samples.
class SamplingObserver : public ShearObserver {
 public:
  SamplingObserver(RunFile& file, VelocityProfile& profile) : file_(file), profile_(profile) {}
  void series(const World& w, const SeriesRecord& r) override {
    profile_.sample(w, true);
    file_.series(w, r);
  }
  void frame(World& w, double t) override { file_.frame(w, t); }

 private:
  RunFile& file_;
  VelocityProfile& profile_;
};

std::vector<double> readAll(int nc, const char* name) {
  int id = -1, nd = 0;
  if (nc_inq_varid(nc, name, &id) != NC_NOERR) return {};
  nc_inq_varndims(nc, id, &nd);
  std::vector<int> dims(static_cast<std::size_t>(nd));
  nc_inq_vardimid(nc, id, dims.data());
  std::size_t n = 1;
  for (int d : dims) {
    std::size_t len = 0;
    nc_inq_dimlen(nc, d, &len);
    n *= len;
  }
  std::vector<double> v(n);
  nc_get_var_double(nc, id, v.data());
  return v;
}

TEST(VelocityProfile, RunFileCarriesTheProfileSlipAndInertialNumber) {
  SceneDef scene = test::smallLayerScene();
  scene.grains.rows = 8;
  World w(scene, generateLoosePacking(scene));
  compact(w);
  const liqcrit::test::ScratchFile scratch("profile_run.nc");
  const std::string& path = scratch.path();
  VelocityProfile profile(w, w.diagnostics().wallHeight);
  {
    RunFile file(path, w, formatScene(scene));
    addProfileOutputs(file, profile, w);
    SamplingObserver obs(file, profile);
    shear(w, obs);
    writeProfileAttributes(file.writer(), summarise(meanOf(profile.run()), scene.shear.velocity), w,
                           profile.run().samples);
    file.close();
  }
  int nc;
  ASSERT_EQ(nc_open(path.c_str(), NC_NOWRITE, &nc), NC_NOERR);
  const std::vector<double> inertial = readAll(nc, "inertial_number");
  ASSERT_EQ(inertial.size(), readAll(nc, "time").size());
  for (double i : inertial) EXPECT_TRUE(std::isfinite(i) && i >= 0.0);
  const std::vector<double> frames = readAll(nc, "frame_time");
  const std::vector<double> z = readAll(nc, "profile_z");
  ASSERT_EQ(z.size(), profile.bands());
  const std::vector<double> prof = readAll(nc, "velocity_profile");
  ASSERT_EQ(prof.size(), frames.size() * z.size());
  EXPECT_TRUE(std::isnan(prof[0]));  // frame 0, the prepared packing: no samples yet
  EXPECT_TRUE(std::isfinite(prof[z.size()]));
  EXPECT_EQ(readAll(nc, "wall_slip_bottom").size(), frames.size());
  for (const char* a :
       {"wall_slip_bottom", "wall_slip_top", "inertial_number_bulk", "inertial_number_bottom",
        "inertial_number_top", "inertial_number_nominal", "wall_slip_length_bottom",
        "wall_slip_length_top", "wall_friction", "wall_grain_diameter"}) {
    double v = std::nan("");
    EXPECT_EQ(nc_get_att_double(nc, NC_GLOBAL, a, &v), NC_NOERR) << a;
    EXPECT_TRUE(std::isfinite(v)) << a;
  }
  nc_close(nc);
}

}  // namespace
}  // namespace liqcrit::sim
