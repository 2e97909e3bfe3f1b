// The surface criteria (liqcrit/criteria_core.hpp): one record layout for the exact search, the
// arc-length diagnostic and the bound-based decision.
//
//   exact search: best = the optimal average (projected, or arc-length for `arc`) [Pa]
//   decision:     best = the exact optimum when the bounds could not decide, else NaN; the
//                 verdict is then the one the certificate proves against sigma_n (1 - tol), and
//                 lower_bound <= optimum <= upper_bound is the proven bracket [Pa]
#include <algorithm>
#include <optional>
#include <utility>

#include "liqcrit/criteria_core.hpp"

namespace liqcrit {

namespace {

const std::vector<std::string>& objectiveNames() {
  static const std::vector<std::string> v{"projected", "arc-length"};
  return v;
}
const std::vector<std::string>& algorithmNames() {
  static const std::vector<std::string> v{"none",
                                          "divide-and-conquer",
                                          "free-dp",
                                          "dinkelbach+per-start-dp",
                                          "reference:dinkelbach+per-start-dp",
                                          "reference:per-start-dp",
                                          "exhaustive",
                                          "min-cut:native-push-relabel",
                                          "min-cut:lemon-preflow",
                                          "min-cut:boost-bk",
                                          "min-cut:boost-push-relabel",
                                          "other"};
  return v;
}
const std::vector<std::string>& certificateNames() {
  static const std::vector<std::string> v{"exact-search",
                                          "no-admissible-surface",
                                          "planar-lower-bound",
                                          "invariant-lower-bound",
                                          "column-max-upper-bound",
                                          "decoupled-upper-bound",
                                          "undecided"};
  return v;
}

double categoryIndex(const std::vector<std::string>& names, const std::string& value) {
  const auto it = std::find(names.begin(), names.end(), value);
  if (it != names.end()) return static_cast<double>(it - names.begin());
  const auto other = std::find(names.begin(), names.end(), "other");
  return other != names.end() ? static_cast<double>(other - names.begin()) : kMissing;
}

class SurfaceCriterion final : public CriterionBase {
 public:
  SurfaceCriterion(std::string name, std::string longName, SurfaceSearch search)
      : CriterionBase(std::move(name), std::move(longName), surfaceFieldSpecs()),
        search_(std::move(search)) {}

  CriterionRecord evaluate(const FieldView& f, const CriterionContext& c) override {
    std::optional<SurfaceResult> found;
    std::optional<Decision> decision;
    if (search_.decide) {
      decision = search_.decide(f, liquefactionLevel(c.sigmaN, c.tolerance));
      if (decision->surface) found = std::move(decision->surface);
    } else {
      found = search_.search(f);
    }
    double best = kMissing;
    const Grid& g = *f.grid;
    const std::size_t columns = g.rowCells();
    std::vector<double> rows(columns, kMissing), z(columns, kMissing);
    double admissible = 0, projected = kMissing, slope = kMissing, angle = kMissing;
    double slopeY = kMissing, angleY = kMissing, periodic = kMissing, objective = kMissing;
    double algorithm = categoryIndex(algorithmNames(), "none"), filled = kMissing,
           iterations = kMissing;
    if (found) {
      const SurfaceResult& s = *found;
      admissible = s.admissible ? 1 : 0;
      if (s.admissible) {
        best = s.average;
        projected = s.projectedAverage;
        for (std::size_t q = 0; q < columns && q < s.rows.size(); ++q) {
          rows[q] = s.rows[q];
          z[q] = s.z[q];
        }
      }
      slope = s.slope;
      angle = s.slopeAngleDeg;
      if (g.rank() == 3) {
        slopeY = s.slopeY;
        angleY = s.slopeAngleYDeg;
      }
      periodic = s.periodic ? 1 : 0;
      objective = categoryIndex(objectiveNames(), s.objective);
      algorithm = categoryIndex(algorithmNames(), s.algorithm);
      filled = static_cast<double>(s.filledCells);
      iterations = s.iterations;
    }
    double certificate = categoryIndex(certificateNames(), "exact-search");
    double lower = best, upper = best;
    CriterionRecord r = makeRecord(name(), best, c);
    if (decision) {
      certificate = categoryIndex(certificateNames(), decision->certificate);
      lower = decision->lowerBound;
      upper = decision->upperBound;
      if (!found) {
        // Proven by a bound against the same level as verdict() uses.
        r.liquefied = decision->liquefied;
        if (decision->certificate == "no-admissible-surface")
          admissible = 0;
        else
          admissible = kMissing;  // not searched
      }
    }
    r.fields = {{admissible}, {projected}, {slope},         {angle},
                {slopeY},     {angleY},    {periodic},      {objective},
                {algorithm},  {filled},    {iterations},    {certificate},
                {lower},      {upper},     std::move(rows), std::move(z)};
    return r;
  }

 private:
  SurfaceSearch search_;
};

}  // namespace

const std::vector<FieldSpec>& surfaceFieldSpecs() {
  using S = FieldShape;
  using K = FieldKind;
  static const std::vector<FieldSpec> specs{
      {"admissible",
       S::kScalar,
       K::kFlag,
       "",
       "1 when some surface avoids the impassable cells",
       {},
       0},
      {"projected_average",
       S::kScalar,
       K::kReal,
       "Pa",
       "projected average of the best surface",
       {},
       0},
      {"slope", S::kScalar, K::kInteger, "1", "slope bound K along x (rows per column)", {}, 0},
      {"slope_angle_deg", S::kScalar, K::kReal, "degree", "slope bound along x as an angle", {}, 0},
      {"slope_y", S::kScalar, K::kInteger, "1", "slope bound along y (rows per column)", {}, 3},
      {"slope_angle_y_deg",
       S::kScalar,
       K::kReal,
       "degree",
       "slope bound along y as an angle",
       {},
       3},
      {"periodic",
       S::kScalar,
       K::kFlag,
       "",
       "1 when the surface closes across the periodic boundary",
       {},
       0},
      {"objective", S::kScalar, K::kCategory, "", "average along the surface", objectiveNames(), 0},
      {"algorithm", S::kScalar, K::kCategory, "", "exact algorithm used", algorithmNames(), 0},
      {"filled_cells",
       S::kScalar,
       K::kInteger,
       "1",
       "masked cells given a value by the mask policy",
       {},
       0},
      {"iterations",
       S::kScalar,
       K::kInteger,
       "1",
       "Dinkelbach iterations or min-cut solves",
       {},
       0},
      {"certificate", S::kScalar, K::kCategory, "", "what proves the verdict", certificateNames(),
       0},
      {"lower_bound", S::kScalar, K::kReal, "Pa", "proven lower bound of the best average", {}, 0},
      {"upper_bound", S::kScalar, K::kReal, "Pa", "proven upper bound of the best average", {}, 0},
      {"rows", S::kColumns, K::kInteger, "1", "row index of the best surface", {}, 0},
      {"z", S::kColumns, K::kReal, "m", "height of the best surface", {}, 0}};
  return specs;
}

std::unique_ptr<Criterion> makeSurfaceCriterion(std::string name, std::string longName,
                                                SurfaceSearch search) {
  return std::make_unique<SurfaceCriterion>(std::move(name), std::move(longName),
                                            std::move(search));
}

std::unique_ptr<Criterion> makeSurfaceCriterion2D(const SurfaceOptions& options, bool decideMode) {
  options.validate();
  SurfaceSearch s;
  auto search = std::make_shared<GraphSurfaceSearch2D>(options);
  s.search = [search](const FieldView& f) { return search->run(f); };
  if (decideMode)
    s.decide = [options](const FieldView& f, double level) { return decide(f, level, options); };
  return makeSurfaceCriterion(
      "surface", "best separating-surface average pore pressure (projected)", std::move(s));
}

std::unique_ptr<Criterion> makeArcCriterion(const SurfaceOptions& options) {
  SurfaceOptions arc = options;
  arc.objective = SurfaceObjective::kArcLength;
  arc.validate();
  SurfaceSearch s;
  auto search = std::make_shared<GraphSurfaceSearch2D>(arc);
  s.search = [search](const FieldView& f) { return search->run(f); };
  return makeSurfaceCriterion("arc", "best separating-surface arc-length average pore pressure",
                              std::move(s));
}

}  // namespace liqcrit
