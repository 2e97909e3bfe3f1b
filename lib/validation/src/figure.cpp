#include "liqcrit/validation/figure.hpp"

#include <cmath>
#include <memory>
#include <sstream>

#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/criteria.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/figures/map_figure.hpp"
#include "liqcrit/frame_report.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/io/run_reader.hpp"

namespace liqcrit::validation {

namespace {

std::string fmtPlain(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Frame f of the run at the scale of its in-run criteria (RunSeries::coarseGrain).
Frame readAtRunScale(io::FrameSource& src, const RunSeries& r, std::size_t f) {
  Frame fr = src.read(f);
  if (!r.coarseGrain.isNone()) {
    std::vector<double> scaled;
    coarseGrain(r.coarseGrain, fr.view(src.grid()), scaled);
    fr.values.swap(scaled);
  }
  return fr;
}

std::size_t criterionIndex(const std::string& name) {
  const std::vector<std::string>& c = scoredCriteria();
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c[k] == name) return k;
  throw InputError("validate: criterion " + name + " is not scored");
}

// Panel (c): per frame, its time and which rows have <P>_h >= (1 - tol) sigma_n (at the run's
// scale); returns the last frame at or before `onset`.
std::size_t liquefiedRows(io::FrameSource& src, const RunSeries& r, double tolerance, double onset,
                          figures::ValidationFigureData& fd) {
  const Grid& g = src.grid();
  const std::size_t nz = g.nz(), nx = g.nx();
  std::size_t eventFrame = 0;
  for (std::size_t f = 0; f < src.frameCount(); ++f) {
    const Frame fr = readAtRunScale(src, r, f);
    const double ft = fr.time.value_or(static_cast<double>(f));
    fd.frameTimes.push_back(ft);
    std::vector<char> rows(nz);
    for (std::size_t k = 0; k < nz; ++k) {
      double sum = 0, n = 0;
      for (std::size_t i = 0; i < nx; ++i)
        if (std::isfinite(fr.values[k * nx + i])) sum += fr.values[k * nx + i], n += 1;
      rows[k] = n > 0 && verdict(sum / n, r.sigmaN, tolerance).liquefied;
    }
    fd.rowsLiquefied.push_back(rows);
    if (ft <= onset + 1e-12) eventFrame = f;
  }
  return eventFrame;
}

// Panel (f): the analyze drawing of frame `frame` (best plane and surface), at the run's scale.
std::string eventMap(io::FrameSource& src, const RunSeries& r, double tolerance, std::size_t frame,
                     Frame& fr) {
  const Grid& g = src.grid();
  std::vector<std::unique_ptr<Criterion>> owned =
      makeCriteria(selectCriteria("planar,surface", 2), g, CriteriaOptions{});
  FrameReport rep;
  fr = readAtRunScale(src, r, frame);
  rep.index = frame;
  rep.time = fr.time;
  rep.sigmaN = r.sigmaN;
  rep.tolerance = tolerance;
  for (const auto& c : owned) rep.criteria.push_back(c.get());
  rep.records = evaluateCriteria(owned, fr.view(g), CriterionContext{r.sigmaN, tolerance});
  std::ostringstream svgOut;
  figures::writeFigureSvg(svgOut, figures::FigureInput{&g, fr.view(g), &rep, r.path,
                                                       "pore_pressure", r.coarseGrain.describe()});
  return svgOut.str();
}

}  // namespace

figures::ValidationFigureData figureData(const RunSeries& r, std::size_t runIndex,
                                         const ValidationResult& result, long figureEvent,
                                         const ValidationOptions& o) {
  const std::size_t planar = criterionIndex("planar"), surface = criterionIndex("surface");
  figures::ValidationFigureData fd;
  fd.title = r.path + ": validation (tolerance " + fmtPlain(o.tolerance) + ", window " +
             fmtPlain(o.window) + " s)";
  fd.sigmaN = r.sigmaN;
  fd.t = r.t;
  fd.mu = r.mu;
  fd.pMean = r.pMean;
  fd.pMax = r.pMax;
  fd.surfaceLiquefied = r.liquefied[surface];
  fd.muThreshold = o.muThreshold;
  std::vector<const EventInfo*> mine;
  for (const EventInfo& e : result.events)
    if (e.run == runIndex) {
      mine.push_back(&e);
      fd.events.push_back({e.onset, e.explained[planar] != 0, e.explained[surface] != 0});
    }
  if (figureEvent >= static_cast<long>(mine.size()))
    throw InputError("--figure-event " + std::to_string(figureEvent) + ": run " + r.path + " has " +
                     std::to_string(mine.size()) + " events");
  long pick = figureEvent;
  for (std::size_t k = 0; pick < 0 && k < mine.size(); ++k)
    if (mine[k]->explained[surface] && !mine[k]->explained[planar]) pick = static_cast<long>(k);
  if (pick < 0 && !mine.empty()) pick = 0;
  if (!io::RunReader(r.path).hasVariable("pore_pressure")) return fd;
  io::ReadOptions ro;
  ro.variable = "pore_pressure";
  std::unique_ptr<io::FrameSource> src = io::openFrames(r.path, ro);
  const double onset = pick >= 0 ? mine[static_cast<std::size_t>(pick)]->onset : -1.0;
  const std::size_t eventFrame = liquefiedRows(*src, r, o.tolerance, onset, fd);
  if (pick < 0) return fd;
  Frame fr;
  fd.eventMap = eventMap(*src, r, o.tolerance, eventFrame, fr);
  const EventInfo& e = *mine[static_cast<std::size_t>(pick)];
  fd.eventMapCaption = "event " + std::to_string(pick) + " at t = " + fmtPlain(e.onset) + " s (" +
                       (e.explained[planar] ? "a plane explains it" : "planes miss it") +
                       (e.explained[surface] ? ", a surface explains it" : "") + "): frame " +
                       std::to_string(eventFrame) + " at t = " + fmtPlain(fr.time.value_or(0.0)) +
                       " s";
  return fd;
}

}  // namespace liqcrit::validation
