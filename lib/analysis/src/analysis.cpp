#include "liqcrit/analysis/analysis.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "frame_json.hpp"
#include "frame_table.hpp"
#include "liqcrit/analysis/frame_range.hpp"
#include "liqcrit/analysis/plausibility.hpp"
#include "liqcrit/criteria.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/figures/map_figure.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/io/output_file.hpp"
#include "liqcrit/io/output_paths.hpp"
#include "liqcrit/io/results_writer.hpp"
#include "liqcrit/io/run_reader.hpp"
#include "liqcrit/io/schema.hpp"

namespace liqcrit::analysis {

namespace {

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string fmt(double v) {
  if (std::isnan(v)) return "nan";
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

// The open outputs of one analysis: the table, JSON and netCDF, each written frame by frame.
class Outputs {
 public:
  Outputs(AnalysisOptions& o, const io::FrameSource& src,
          const std::vector<const Criterion*>& criteria, double firstSigmaN)
      : o_(o) {
    const Grid& grid = src.grid();
    std::ostream* jsonStream = nullptr;
    if (o.json == "-") {
      jsonStream = &std::cout;
      o.quiet = true;
    } else if (!o.json.empty()) {
      jsonFile_.emplace("--json", o.json);
      jsonStream = &jsonFile_->stream();
    }
    if (jsonStream) {
      js_ = std::make_unique<io::JsonWriter>(*jsonStream);
      beginJson(src, criteria);
    }
    if (!o.out.empty()) {
      io::ResultsWriterOptions wo;
      wo.source = src.path();
      wo.variable = src.variable();
      wo.tolerance = o.tolerance;
      wo.coarseGrain = o.coarseGrain;
      wo.history = o.history;
      ncFile_.emplace("--out", o.out);
      nc_ = std::make_unique<io::ResultsWriter>(ncFile_->writePath(), grid, criteria, wo);
    }
    if (!o.quiet && std::isfinite(firstSigmaN))
      table_.emplace(std::cout, criteria, firstSigmaN,
                     TableSettings{o.tolerance, grid.x.periodic, o.slope, grid.cells(),
                                   o.coarseGrain.describe()});
    grid_ = &grid;
  }

  void frame(const FrameReport& r) {
    if (table_) {
      table_->row(r);
      io::checkStdout();
    }
    if (js_) {
      writeJsonFrame(*js_, *grid_, r);
      js_->flush();
      if (jsonFile_) jsonFile_->check();
      if (o_.json == "-") io::checkStdout();
    }
    if (nc_) nc_->append({r.index, r.time, r.sigmaN}, r.records);
  }

  void close() {
    if (table_) {
      table_->summary();
      io::checkStdout();
    }
    if (js_) {
      js_->endArray();
      js_->endObject();
      js_->flush();
      if (jsonFile_) jsonFile_->commit();
      if (o_.json == "-") io::checkStdout();
    }
    if (nc_) {
      nc_->close();
      ncFile_->commit();
    }
  }

 private:
  void beginJson(const io::FrameSource& src, const std::vector<const Criterion*>& criteria) {
    const Grid& grid = src.grid();
    io::JsonWriter& js = *js_;
    js.beginObject();
    js.key("liqcrit_schema").value("results");
    js.key("liqcrit_schema_version").value(io::kResultsSchemaVersion);
    js.key("input").value(src.path());
    js.key("variable").value(src.variable());
    js.key("format").value(src.format());
    js.key("rank").value(grid.rank());
    js.key("shape").array(grid.rank() == 2
                              ? std::vector<int>{int(grid.nz()), int(grid.nx())}
                              : std::vector<int>{int(grid.nz()), int(grid.ny()), int(grid.nx())});
    js.key("periodic").value(grid.x.periodic);
    js.key("tolerance").value(o_.tolerance);
    const CoarseGrain& cg = o_.coarseGrain;
    js.key("coarse_grain").beginObject();
    js.key("method").value(cg.method());
    js.key("length");
    if (cg.kind == CoarseGrain::Kind::kLength)
      js.value(cg.length);
    else
      js.null();
    js.key("description").value(cg.describe());
    js.endObject();
    js.key("criteria").beginArray();
    for (const Criterion* c : criteria) js.value(c->name());
    js.endArray();
    js.key("frames").beginArray();
  }

  AnalysisOptions& o_;
  const Grid* grid_ = nullptr;
  std::optional<io::OutputFile> jsonFile_, ncFile_;
  std::unique_ptr<io::JsonWriter> js_;
  std::unique_ptr<io::ResultsWriter> nc_;
  std::optional<FrameTable> table_;
};

std::unique_ptr<io::FrameSource> openSource(const AnalysisOptions& o) {
  io::ReadOptions ro;
  ro.variable = o.variable;
  ro.dims = splitList(o.dims);
  ro.units = o.units;
  if (!o.periodic.empty()) ro.periodic = o.periodic == "yes";
  std::unique_ptr<io::FrameSource> src = io::openFrames(o.input, ro);
  for (const std::string& w : src->warnings())
    std::fprintf(stderr, "liqcrit analyze: warning: %s\n", w.c_str());
  return src;
}

FrameRange selectFrames(const AnalysisOptions& o, const io::FrameSource& src) {
  const FrameRange range = o.frames.empty() ? FrameRange{0, src.frameCount()}
                                            : parseFrameRange(o.frames, src.frameCount());
  if (o.figureFrame && !o.figure.empty() &&
      (*o.figureFrame < static_cast<long long>(range.begin) ||
       *o.figureFrame >= static_cast<long long>(range.end)))
    throw InputError("--figure-frame " + std::to_string(*o.figureFrame) +
                     ": not among the analysed frames (" + std::to_string(range.begin) + " to " +
                     std::to_string(range.end - 1) + ")");
  return range;
}

void writeFigure(const AnalysisOptions& o, const io::FrameSource& src, const FrameReport& report,
                 const std::vector<double>& values) {
  const Grid& grid = src.grid();
  figures::FigureInput fi{.grid = &grid,
                          .view = FieldView{&grid, values.data()},
                          .report = &report,
                          .source = src.path(),
                          .variable = src.variable(),
                          .coarseGrain = o.coarseGrain.describe()};
  io::OutputFile file("--figure", o.figure);
  figures::writeFigureSvg(file.stream(), fi);
  file.commit();
}

}  // namespace

void AnalysisOptions::validate() const {
  if (units) io::pressureUnitFactor(*units, "--units");  // refuses a unit it cannot convert
  coarseGrain.validate("--coarse-grain");
  if (!(tolerance >= 0.0 && tolerance < 1.0))
    throw InputError("--tolerance " + fmt(tolerance) +
                     ": must be in [0, 1) (a fraction of sigma_n)");
  if (!periodic.empty() && periodic != "yes" && periodic != "no")
    throw InputError("--periodic '" + shortened(periodic) + "': expected yes or no");
  if (!figure.empty() && (figure.size() < 4 || figure.substr(figure.size() - 4) != ".svg"))
    throw InputError("--figure " + shortened(figure) +
                     ": only .svg figures are written (name it FILE.svg)");
  const std::pair<const char*, const std::string*> outputs[] = {
      {"--json", &json}, {"--out", &out}, {"--figure", &figure}};
  for (const auto& [option, path] : outputs)
    if (!path->empty()) io::checkOutputPath(option, *path);
  for (const auto& [option, path] : outputs) io::refuseOverwritingInput(option, *path, input);
}

SurfaceOptions surfaceOptions(const AnalysisOptions& o) {
  SurfaceOptions so;
  so.slope = o.slope;
  so.slopeY = o.slopeY;
  so.maxAngleDeg = o.maxAngle;
  // Periodicity comes from the grid's axes (the reader applies --periodic to them).
  if (o.mask == "impassable") {
    so.mask = MaskPolicy::kImpassable;
  } else if (o.mask == "row-mean") {
    so.mask = MaskPolicy::kFillRowMean;
  } else if (o.mask.rfind("fill:", 0) == 0) {
    so.mask = MaskPolicy::kFillValue;
    try {
      std::size_t used = 0;
      so.fillValue = std::stod(o.mask.substr(5), &used);
      if (used != o.mask.size() - 5) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError("--mask '" + shortened(o.mask) + "': expected fill:VALUE with VALUE in Pa");
    }
  } else {
    throw InputError("--mask '" + shortened(o.mask) +
                     "': expected impassable, row-mean or fill:VALUE");
  }
  so.validate();
  return so;
}

int analyzeFile(AnalysisOptions o) {
  // Here, not in validate(): it opens the input, which --isolate does only in its child.
  if (o.coarseGrain.kind == CoarseGrain::Kind::kModel)
    io::checkModelDiscretisation(o.input, "--coarse-grain model");
  std::unique_ptr<io::FrameSource> src = openSource(o);
  const Grid& grid = src->grid();
  const FrameRange range = selectFrames(o, *src);
  CriteriaOptions co;
  co.surface = surfaceOptions(o);
  co.decide = o.decide;
  std::vector<std::unique_ptr<Criterion>> owned =
      makeCriteria(selectCriteria(o.criteria, grid.rank()), grid, co);
  std::vector<const Criterion*> criteria;
  for (const auto& c : owned) criteria.push_back(c.get());
  // sigma_n of every selected frame, checked before any work.
  std::vector<double> sigmaNs;
  for (std::size_t k = range.begin; k < range.end; ++k)
    sigmaNs.push_back(io::frameSigmaN(o.sigmaN, *src, k));

  Outputs outputs(o, *src, criteria, sigmaNs.empty() ? kMissing : sigmaNs.front());
  PlausibilityCheck check(
      src->format() == "csv" ? src->path() : src->path() + ": variable '" + src->variable() + "'",
      src->pressureUnits(), src->unitFactor());
  const bool progress = isatty(STDERR_FILENO) && range.end - range.begin > 50;
  std::optional<FrameReport> figureReport;
  std::vector<double> figureValues, filtered;
  for (std::size_t k = range.begin; k < range.end; ++k) {
    Frame frame = src->read(k);
    FrameReport r;
    r.index = k;
    r.time = frame.time;
    r.sigmaN = sigmaNs[k - range.begin];
    r.tolerance = o.tolerance;
    r.criteria = criteria;
    const FieldView raw = frame.view(grid);
    if (countValid(raw) == 0)
      throw InputError(src->path() + ": variable " + src->variable() + ", frame " +
                       std::to_string(k) + ": every cell is missing");
    // The criteria read the map at the chosen scale (a copy only when coarse-grained).
    FieldView view = raw;
    if (!o.coarseGrain.isNone()) {
      checkFieldLimits(raw);  // the criteria's limits, on the stored map: no overflow in the sums
      coarseGrain(o.coarseGrain, raw, filtered);
      view.values = filtered.data();
    }
    r.records = evaluateCriteria(owned, view, CriterionContext{r.sigmaN, o.tolerance});
    // After the criteria: a map they refuse gets its one-line error, not warnings before it.
    // The plausibility checks read the map as stored (a sentinel is not smoothed away).
    for (const std::string& w : check.frame(k, raw, r.sigmaN))
      std::fprintf(stderr, "liqcrit analyze: warning: %s\n", w.c_str());
    outputs.frame(r);
    const CriterionRecord* plane = r.find("planar");
    const bool wanted =
        o.figureFrame
            ? static_cast<long long>(k) == *o.figureFrame
            : (!figureReport || (plane && plane->margin > figureReport->find("planar")->margin));
    if (!o.figure.empty() && wanted) {
      figureReport = r;
      // The figure shows the map the criteria read; the frame is not read after this.
      if (o.coarseGrain.isNone())
        figureValues = std::move(frame.values);
      else
        figureValues = filtered;
    }
    if (progress && (k - range.begin) % 100 == 0)
      std::fprintf(stderr, "\ranalyze: frame %zu of %zu", k - range.begin + 1,
                   range.end - range.begin);
  }
  if (progress) std::fprintf(stderr, "\n");
  outputs.close();
  if (!o.figure.empty() && figureReport) writeFigure(o, *src, *figureReport, figureValues);
  return 0;
}

}  // namespace liqcrit::analysis
