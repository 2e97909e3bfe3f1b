// The data of `validate --figure` for one run (drawn by figures::writeValidationFigure): its
// series, its events with the criteria that explain them, the liquefied rows of every frame and
// the map at the chosen event (its best plane and surface, the analyze drawing).
#pragma once

#include <cstddef>

#include "liqcrit/figures/validation_figure.hpp"
#include "liqcrit/validation/validation.hpp"

namespace liqcrit::validation {

// `event` counts from 0 within the run; -1 picks the first event that only a surface explains,
// else the first. Throws InputError for an event the run does not have.
figures::ValidationFigureData figureData(const RunSeries& run, std::size_t runIndex,
                                         const ValidationResult& result, long event,
                                         const ValidationOptions& options);

}  // namespace liqcrit::validation
