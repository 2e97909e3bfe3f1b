// Criteria as data: every criterion is a function FieldView -> CriterionRecord, and every output
// (table, JSON, netCDF, figure, the simulator's in-run series) is written from these records.
//
//   best              Pa   the criterion's value: the best average over its family of
//                          separating sets (layer mean, max cell, best plane, best surface ...)
//   margin            1    (best - sigma_n) / sigma_n
//   effective stress  Pa   sigma_n - best (the stress the grain contacts still carry there)
//   liquefied              sigma_n - best <= tolerance * sigma_n
//
// The tolerance is relative to sigma_n; tolerance = 0 is the paper's criterion
// best >= sigma_n (Goren et al., eq. Criterion2). The verdict is computed by verdict() only.
// What each criterion computes and why: docs/physics.md section 3 and docs/surfaces.md.
//
// A criterion declares its geometry (the plane, the surface, the cell of the maximum, a
// certificate ...) as a list of FieldSpecs: name, shape, kind and units. The writers are driven
// by that list, so a new criterion reaches every output without touching them.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "liqcrit/field.hpp"

namespace liqcrit {

// --- the verdict ------------------------------------------------------------------------------

// Relative to sigma_n. Measured on the shipped undrained run (datasets/runs/undrained_seed1.nc):
// mu_a against the effective stress s = (sigma_n - <P>) / sigma_n is linear, mu_a = 0.254 s, and
// reaches the liquefaction threshold mu_a = 0.01 at s = 0.039 [0.037, 0.043] (docs/physics.md
// section 3.5, scripts/fit_tolerance.py).
inline constexpr double kDefaultTolerance = 0.04;

struct Verdict {
  double margin = kMissing;           // (best - sigma_n) / sigma_n
  double effectiveStress = kMissing;  // sigma_n - best, Pa
  bool liquefied = false;             // sigma_n - best <= tolerance * sigma_n
};

// NaN best (no admissible set) is never liquefied. sigmaN > 0, tolerance in [0, 1).
Verdict verdict(double best, double sigmaN, double tolerance);
// The pressure a criterion's best must reach: sigma_n (1 - tolerance), Pa.
double liquefactionLevel(double sigmaN, double tolerance);

// --- geometry and certificates as data ---------------------------------------------------------

enum class FieldShape {
  kScalar,     // one value
  kRows,       // one value per z row (Nz)
  kColumns,    // one value per column of the surface: Nx (2D), Ny x Nx (3D)
  kIntervals,  // up to (Nz + 1) / 2 [begin, end] pairs (m), as many as there are
};

enum class FieldKind {
  kReal,      // double; NaN = missing
  kInteger,   // whole numbers stored as double; NaN = missing (written as -1 in netCDF)
  kFlag,      // 0 or 1
  kCategory,  // index into FieldSpec::categories
};

struct FieldSpec {
  std::string name;  // e.g. "best_z"; the netCDF name is CRITERION_NAME
  FieldShape shape = FieldShape::kScalar;
  FieldKind kind = FieldKind::kReal;
  std::string units;  // CF units ("Pa", "m", "1", "degree"); empty: none
  std::string longName;
  std::vector<std::string> categories;  // kCategory only
  int rank = 0;                         // 0: every rank; 2 or 3: only maps of that rank
};

// How many values a field of `shape` holds on `grid`: 1, Nz, Ny*Nx, or 2 per interval slot
// ((Nz + 1) / 2 slots: an interval needs a row at or above the level and one below between
// two). Records may hold fewer intervals; writers pad to this size.
std::size_t intervalSlots(const Grid& grid);
std::size_t fieldSize(FieldShape shape, const Grid& grid);

// What one criterion found on one frame.
struct CriterionRecord {
  std::string name;
  double best = kMissing;  // Pa
  double margin = kMissing;
  double effectiveStress = kMissing;  // Pa
  bool liquefied = false;
  // One entry per FieldSpec of the criterion (same order). Scalars have one value, rows Nz,
  // columns Ny*Nx, intervals 2 per interval (begin, end, begin, end ...).
  std::vector<std::vector<double>> fields;

  // The values of field `name`; nullptr when the criterion has no such field.
  const std::vector<double>* field(const std::vector<FieldSpec>& specs,
                                   const std::string& name) const;
};

// --- the criteria -----------------------------------------------------------------------------

struct SurfaceOptions;

struct CriterionContext {
  double sigmaN = 0.0;                   // Pa, > 0
  double tolerance = kDefaultTolerance;  // relative to sigma_n
};

// One criterion, set up for one grid (it may keep workspaces between frames; not thread-safe:
// build one set per thread).
class Criterion {
 public:
  virtual ~Criterion() = default;
  virtual const std::string& name() const = 0;
  virtual const std::string& longName() const = 0;  // one line, for headers and long_name
  virtual const std::vector<FieldSpec>& fields() const = 0;
  // Throws InputError when the frame cannot be evaluated (e.g. every cell missing).
  virtual CriterionRecord evaluate(const FieldView& f, const CriterionContext& c) = 0;
};

// For implementers: a record of criterion `name` with `best` and the verdict filled in (the
// geometry fields are the caller's).
CriterionRecord makeRecord(const std::string& name, double best, const CriterionContext& c);

// For implementers: the name, long name and field table held as data.
class CriterionBase : public Criterion {
 public:
  CriterionBase(std::string name, std::string longName, std::vector<FieldSpec> specs)
      : name_(std::move(name)), longName_(std::move(longName)), specs_(std::move(specs)) {}
  const std::string& name() const override { return name_; }
  const std::string& longName() const override { return longName_; }
  const std::vector<FieldSpec>& fields() const override { return specs_; }

 private:
  std::string name_, longName_;
  std::vector<FieldSpec> specs_;
};

}  // namespace liqcrit
