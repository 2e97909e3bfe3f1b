// VelocityProfile: the free grains' mean x-velocity in bands across the layer, sampled at the
// series records and averaged over each frame interval (and over the shear's second half); the
// walls' slip and the shear rates it gives (docs/simulator.md "Velocity profile and wall slip").
//
// Bands. s = (z - z_b) / (z_t - z_b), with z_b and z_t the wall centre lines (where the glued
// grains' centres lie, moving with their wall). The free grains fill the gap between the walls'
// inner surfaces, s_lo = r_b / H0 to s_hi = 1 - r_t / H0 (r_b, r_t the mean glued-grain radii,
// H0 the wall height at the shear start); it is cut into n = max(3, round(gap / d_mean)) bands
// of equal width in s, about one mean diameter each, fixed in s (they stretch with the layer).
// A grain below the first band (in a valley of the wall) counts in the first, one above the
// last in the last.
//
// No slip: a linear (Couette) profile between the wall centre lines, v_ns(s) = V s. A wall's
// slip is the first free row's velocity relative to that wall over the no-slip value at the
// row's mean position <s>:
//   slip_bottom = <v_x>_0 / (V <s>_0),   slip_top = (V - <v_x>_{n-1}) / (V (1 - <s>_{n-1})).
// 1: no slip; above 1 the row slides along the wall; below 1 the row is held and the shear sits
// further in.
//
// Slip lengths (m), from the bulk line v_B(z) = a + gamma_B z (the least-squares line below, z
// from the bottom centre line): how far beyond its wall's centre line the bulk line reaches the
// wall's velocity,
//   b_bottom = v_B(0) / gamma_B,   b_top = (V - v_B(H)) / gamma_B.
// 0: the bulk shears as if both walls were no-slip rows of grains at their centre lines; b > 0
// counts a wall's slide and a shear band next to it together (the velocity the bulk does not
// carry, b gamma_B); b < 0: the wall drags rows along with it (the bulk's no-slip plane lies
// inside the layer).
//
// Shear rates (1/s), for the inertial number (inertial_number.hpp):
//   bulk:      least-squares slope of <v_x> against z = <s> H over the bands whose centre lies
//              in the middle half of the gap;
//   near wall: (<v_x>_1 - <v_x>_0) / ((<s>_1 - <s>_0) H) at the bottom, the same with the last
//              two bands at the top.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace liqcrit::io {
class RunWriter;
}

namespace liqcrit::sim {

class World;
class RunFile;
class CheckpointWriter;
class CheckpointReader;

// Sums over samples, per band: v_x (m/s), s, and the number of grains seen; the wall height
// summed over the samples (m).
struct ProfileSums {
  std::vector<double> vx, s, count;
  double heightSum = 0.0;
  std::size_t samples = 0;
  void reset(std::size_t bands);
  void add(const ProfileSums& other);
};

// Means per band (NaN where no grain was seen) and the mean wall height (m).
struct ProfileMean {
  std::vector<double> vx, s;
  double wallHeight = std::numeric_limits<double>::quiet_NaN();
};
ProfileMean meanOf(const ProfileSums& sums);

struct ProfileSummary {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double slipBottom = kNaN, slipTop = kNaN;
  double shearRateBulk = kNaN, shearRateBottom = kNaN, shearRateTop = kNaN;  // 1/s
  double shearRateNominal = kNaN;                                            // V / H (1/s)
  double slipLengthBottom = kNaN, slipLengthTop = kNaN;                      // m
};
// The slips and shear rates of a mean profile for top-wall velocity `velocity` (m/s).
ProfileSummary summarise(const ProfileMean& mean, double velocity);

class VelocityProfile {
 public:
  // Bands from the World's glued grains and the wall height at the shear start `wallHeight0`
  // (m; a resumed run passes its cursor's, so that its bands are the run's).
  VelocityProfile(const World& world, double wallHeight0);
  // From band edges in s (tests; `edges` increasing, at least 4 values: 3 bands).
  explicit VelocityProfile(std::vector<double> edges);

  std::size_t bands() const { return centres_.size(); }
  const std::vector<double>& centres() const { return centres_; }
  const std::vector<double>& edges() const { return edges_; }
  // The band of scaled height s (clamped to the first and last).
  std::size_t bandOf(double s) const;

  // One sample of the World's free grains: into the last sample, the interval and, with
  // `intoRun`, the run's sums.
  void sample(const World& world, bool intoRun);
  // One sample from plain arrays (n free grains): positions z (m), velocities vx (m/s), the wall
  // centre lines zb, zt (m).
  void sample(std::size_t n, const double* z, const double* vx, double zb, double zt, bool intoRun);
  const ProfileSums& last() const { return last_; }
  // The sums since the previous take (then cleared).
  ProfileSums takeInterval();
  const ProfileSums& run() const { return run_; }

  // The interval's and the run's sums, for checkpoints (run_checkpoint.hpp: blocks profile_*,
  // at the end of the file). load() reads them when the reader has blocks left (an older
  // checkpoint has none: the sums restart at 0); throws InputError on a band count that is not
  // this profile's.
  void save(CheckpointWriter& out) const;
  void load(CheckpointReader& in);

 private:
  std::vector<double> edges_, centres_;
  ProfileSums last_, interval_, run_;
};

// Declares the profile's run-file outputs and registers their writers: dimension and
// coordinate profile_z (the bands' centres in s), velocity_profile(frame, profile_z) and
// wall_slip_bottom, wall_slip_top over frame (each the mean of the samples since the previous
// frame), and inertial_number over time (bulk, from the record's own sample). The profile must
// be sampled before each series record is written and must outlive the file.
void addProfileOutputs(RunFile& file, VelocityProfile& profile, const World& world);
// The run's summary as global attributes (wall_slip_bottom, wall_slip_top, inertial_number_bulk,
// inertial_number_bottom, inertial_number_top, inertial_number_nominal, wall_slip_length_bottom,
// wall_slip_length_top (m), profile_samples).
void writeProfileAttributes(io::RunWriter& writer, const ProfileSummary& summary,
                            const World& world, std::size_t samples);

}  // namespace liqcrit::sim
