// The liquefaction criteria inside a run (scene section [criterion], scene_def.hpp): the
// criteria list's in-run entries (liqcrit/criteria.hpp inRunCriteria(): the layer mean, maximum,
// best plane and best surface, slope K) evaluated on the fluid's pressure map (row-major [z][x], x
// periodic), coarse-grained as the scene says (criterion.coarse_grain), with the same code
// `liqcrit analyze --coarse-grain` runs on the run file's frames. The fluid stage
// calls evaluate() every criterion.interval fluid steps and at every series record, and keeps the
// peaks (the maxima since the last record).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/criterion.hpp"
#include "liqcrit/field.hpp"

namespace liqcrit::sim {

class InRunCriteria {
 public:
  // How many criteria the list evaluates in runs (fixed: the checkpoint keeps their peaks in an
  // array); the constructor refuses a list that disagrees.
  static constexpr std::size_t kCount = 4;
  // Their names, in list order, and their series in the run file (the entry's runSeries): the
  // value at each record, and SERIES_peak, the maximum since the previous record.
  static const std::array<std::string, kCount>& names();
  static const std::array<std::string, kCount>& series();
  // True for the series the fluid stage writes itself (p_mean, p_max): only their peak is added.
  static bool fluidWritesValue(std::size_t k);

  // `coarseGrain` (scene key criterion.coarse_grain) is applied to every map before the
  // criteria read it; a LENGTH uses the cell size dz of the grid at the start of shear.
  InRunCriteria(std::size_t nz, std::size_t nx, double dz, double dx, int slope,
                const CoarseGrain& coarseGrain = {});
  // The four best values (Pa) of `map` (coarse-grained first).
  std::array<double, kCount> evaluate(const std::vector<double>& map, double sigmaN);

  // Where the last evaluate() found them: the best plane's row, and the best surface's row in
  // each column (empty when no surface was admissible) and whether it closes across x = 0.
  int planeRow() const;
  std::vector<int> surfaceRows(bool* periodic) const;

 private:
  Grid grid_;
  CoarseGrain coarseGrain_;
  std::vector<double> filtered_;  // the coarse-grained map of the last evaluate()
  std::vector<std::unique_ptr<Criterion>> criteria_;
  std::array<CriterionRecord, kCount> records_;
  // The map and sigma_n of the last evaluate(): a frame and a series record at the same step
  // ask for the same map, which is then not searched again.
  std::size_t planar_ = 0, surface_ = 0;  // their positions in names()
  std::vector<double> lastMap_;
  double lastSigmaN_ = 0.0;
  std::array<double, kCount> lastBest_{};
};

}  // namespace liqcrit::sim
