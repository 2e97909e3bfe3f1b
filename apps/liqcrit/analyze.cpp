// `liqcrit analyze INPUT`: reads pressure maps frame by frame and writes, for every criterion of
// the list (liqcrit/criteria.hpp), its record: a table, JSON, netCDF and a figure.
#include <unistd.h>

#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "commands.hpp"
#include "figure_svg.hpp"
#include "frame_report.hpp"
#include "frame_selection.hpp"
#include "isolate.hpp"
#include "json_writer.hpp"
#include "liqcrit/criteria.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/io/results_writer.hpp"
#include "liqcrit/io/schema.hpp"
#include "output_file.hpp"
#include "output_paths.hpp"
#include "pressure_unit.hpp"

namespace po = boost::program_options;

namespace liqcrit::app {

namespace {

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct AnalyzeOptions {
  std::string input;
  std::string variable;
  std::string dims;
  std::optional<double> sigmaN;
  std::string frames;
  std::string periodic;  // empty: the file's `periodic` attribute, else periodic
  std::string json;
  std::string out;
  std::string figure;
  std::optional<long long> figureFrame;
  bool quiet = false;
  std::string criteria;  // empty: the default set
  int slope = 1;
  std::optional<int> slopeY;
  std::optional<double> maxAngle;
  std::string mask = "impassable";
  bool decide = false;
  double tolerance = kDefaultTolerance;
  std::optional<std::string> units;
  bool isolate = false;
  IsolateLimits limits;
};

SurfaceOptions surfaceOptions(const AnalyzeOptions& opt) {
  SurfaceOptions so;
  so.slope = opt.slope;
  so.slopeY = opt.slopeY;
  so.maxAngleDeg = opt.maxAngle;
  // Periodicity comes from the grid's axes (the reader applies --periodic to them).
  if (opt.mask == "impassable") {
    so.mask = MaskPolicy::kImpassable;
  } else if (opt.mask == "row-mean") {
    so.mask = MaskPolicy::kFillRowMean;
  } else if (opt.mask.rfind("fill:", 0) == 0) {
    so.mask = MaskPolicy::kFillValue;
    try {
      std::size_t used = 0;
      so.fillValue = std::stod(opt.mask.substr(5), &used);
      if (used != opt.mask.size() - 5) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError("--mask '" + opt.mask + "': expected fill:VALUE with VALUE in Pa");
    }
  } else {
    throw InputError("--mask '" + opt.mask + "': expected impassable, row-mean or fill:VALUE");
  }
  so.validate();
  return so;
}

std::string fmt(double v, int precision = 6) {
  if (std::isnan(v)) return "nan";
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

// sigma_n of frame `k`: the option wins, then the file (one value or one per frame).
double frameSigmaN(const AnalyzeOptions& opt, const io::FrameSource& src, std::size_t k) {
  double s = kMissing;
  std::string from;
  if (opt.sigmaN) {
    s = *opt.sigmaN;
    from = "--sigma-n";
  } else if (src.sigmaN().size() == 1) {
    s = src.sigmaN()[0];
    from = src.path() + ": sigma_n";
  } else if (src.sigmaN().size() == src.frameCount() && !src.sigmaN().empty()) {
    s = src.sigmaN()[k];
    from = src.path() + ": sigma_n[" + std::to_string(k) + "]";
  } else {
    throw InputError(src.path() +
                     ": no sigma_n in the file (attribute or variable); give --sigma-n PA");
  }
  if (!(s > 0.0) || !std::isfinite(s))
    throw InputError(from + " = " + fmt(s) + " Pa: sigma_n must be a positive number of pascals");
  return s;
}

// --- table ------------------------------------------------------------------------------------

class Table {
 public:
  Table(std::ostream& os, const std::vector<const Criterion*>& criteria, double firstSigmaN,
        double tolerance)
      : os_(os), criteria_(criteria), unit_(pressureUnit(firstSigmaN)) {
    os_ << "# pressures in " << unit_.name
        << "; margin = (best - sigma_n) / sigma_n; liquefied: sigma_n - best <= " << tolerance
        << " sigma_n\n";
    os_ << std::left << std::setw(7) << "frame" << std::setw(11) << "time_s" << std::setw(10)
        << "sigma_n";
    for (const Criterion* c : criteria_) {
      os_ << std::setw(kValue) << c->name() << std::setw(kMargin) << "margin";
      if (c->name() == "planar") os_ << std::setw(kValue) << "plane_z_m";
    }
    os_ << "liquefied\n";
  }

  void row(const FrameReport& r) {
    os_ << std::left << std::setw(7) << r.index << std::setw(11) << (r.time ? fmt(*r.time, 5) : "-")
        << std::setw(10) << fmt(r.sigmaN * unit_.scale, 5);
    std::string liquefied;
    for (std::size_t c = 0; c < criteria_.size(); ++c) {
      const CriterionRecord& rec = r.records[c];
      os_ << std::setw(kValue) << fmt(rec.best * unit_.scale, 6) << std::setw(kMargin)
          << fmt(rec.margin, 3);
      if (rec.name == "planar") os_ << std::setw(kValue) << fmt(r.scalar("planar", "best_z"), 4);
      if (rec.liquefied) liquefied += (liquefied.empty() ? "" : ",") + rec.name;
      Tally& t = tally_[c];
      t.liquefied += rec.liquefied ? 1 : 0;
      if (!std::isnan(rec.margin) && (std::isnan(t.bestMargin) || rec.margin > t.bestMargin)) {
        t.bestMargin = rec.margin;
        t.bestFrame = r.index;
      }
    }
    os_ << (liquefied.empty() ? "-" : liquefied) << "\n";
    ++frames_;
  }

  // One closing line per criterion: how many frames it calls liquefied, and its closest frame.
  void summary() {
    os_ << "# " << frames_ << " frames analysed\n";
    for (std::size_t c = 0; c < criteria_.size(); ++c) {
      const Tally& t = tally_[c];
      os_ << "# " << std::left << std::setw(12) << criteria_[c]->name() << " liquefied in "
          << t.liquefied << " of " << frames_ << " frames; highest margin " << fmt(t.bestMargin, 3);
      if (!std::isnan(t.bestMargin)) os_ << " (frame " << t.bestFrame << ")";
      os_ << "\n";
    }
  }

 private:
  struct Tally {
    std::size_t liquefied = 0, bestFrame = 0;
    double bestMargin = kMissing;
  };
  static constexpr int kValue = 12, kMargin = 10;
  std::ostream& os_;
  std::vector<const Criterion*> criteria_;
  PressureUnit unit_;
  std::vector<Tally> tally_ = std::vector<Tally>(criteria_.size());
  std::size_t frames_ = 0;
};

// --- JSON -------------------------------------------------------------------------------------

void writeJsonValue(JsonWriter& js, const FieldSpec& f, double v) {
  if (std::isnan(v)) {
    js.null();
  } else if (f.kind == FieldKind::kInteger) {
    js.value(static_cast<long long>(v));
  } else if (f.kind == FieldKind::kFlag) {
    js.value(v != 0.0);
  } else if (f.kind == FieldKind::kCategory) {
    const auto q = static_cast<std::size_t>(v);
    if (q < f.categories.size())
      js.value(f.categories[q]);
    else
      js.null();
  } else {
    js.value(v);
  }
}

void writeJsonRecord(JsonWriter& js, const Grid& g, const Criterion& c, const CriterionRecord& r) {
  js.key(c.name()).beginObject();
  js.key("best_average").value(r.best);
  js.key("margin").value(r.margin);
  js.key("effective_stress").value(r.effectiveStress);
  js.key("liquefied").value(r.liquefied);
  const auto& specs = c.fields();
  for (std::size_t s = 0; s < specs.size() && s < r.fields.size(); ++s) {
    const FieldSpec& f = specs[s];
    if (f.rank != 0 && f.rank != g.rank()) continue;
    const std::vector<double>& v = r.fields[s];
    js.key(f.name);
    if (f.shape == FieldShape::kScalar) {
      writeJsonValue(js, f, v.empty() ? kMissing : v[0]);
    } else if (f.shape == FieldShape::kIntervals) {
      js.beginArray();
      for (std::size_t q = 0; q + 1 < v.size(); q += 2)
        js.array(std::vector<double>{v[q], v[q + 1]});
      js.endArray();
    } else if (f.kind == FieldKind::kReal) {
      js.array(v);
    } else {
      std::vector<int> ints(v.size());
      for (std::size_t q = 0; q < v.size(); ++q)
        ints[q] = std::isnan(v[q]) ? -1 : static_cast<int>(v[q]);
      js.array(ints);
    }
  }
  js.endObject();
}

// The frame object: the contract keys (index, time, sigma_n, mean, max, max_at) then one object
// per criterion, named as in the list.
void writeJsonFrame(JsonWriter& js, const Grid& g, const FrameReport& r) {
  js.beginObject();
  js.key("index").value(r.index);
  js.key("time");
  if (r.time) {
    js.value(*r.time);
  } else {
    js.null();
  }
  js.key("sigma_n").value(r.sigmaN);
  if (const CriterionRecord* m = r.find("p_mean")) js.key("mean").value(m->best);
  if (const CriterionRecord* m = r.find("p_max")) {
    js.key("max").value(m->best);
    js.key("max_at").beginObject();
    js.key("z").value(r.scalar("p_max", "z"));
    if (g.rank() == 3) js.key("y").value(r.scalar("p_max", "y"));
    js.key("x").value(r.scalar("p_max", "x"));
    js.endObject();
  }
  for (std::size_t c = 0; c < r.records.size(); ++c)
    writeJsonRecord(js, g, *r.criteria[c], r.records[c]);
  js.endObject();
}

}  // namespace

int runAnalyze(int argc, char** argv) {
  AnalyzeOptions opt;
  std::string criteriaHelp = "comma list of criteria, or all; always computed: ";
  std::string defaults, optional;
  for (const CriterionEntry& e : criterionList()) {
    if (e.always)
      criteriaHelp += e.name + " ";
    else
      (e.byDefault ? defaults : optional) += e.name + " (" + e.summary + ") ";
  }
  criteriaHelp += "; by default also: " + defaults + "; on request: " + optional;
  po::options_description visible(
      "usage: liqcrit analyze INPUT [options]\n\n"
      "Reads pressure maps (netCDF, HDF5 or CSV; excess pore pressure, arrays [time][z][x] or\n"
      "[time][z][y][x]) and reports, frame by frame, how close the layer is to liquefaction.\n"
      "Each criterion gives its best average over its family of separating sets (the layer, the\n"
      "maximum cell, horizontal planes, graph surfaces with at most K rows of climb per column,\n"
      "...), the margin (best - sigma_n) / sigma_n and the verdict: liquefied when\n"
      "sigma_n - best <= tolerance * sigma_n.\n\n"
      "Dimensions are found by name (time/t/frame, z/height/depth, y, x), CF `axis` or\n"
      "`standard_name`; name them with --dims when they are not (netCDF and HDF5).\n\noptions");
  std::string sigmaNText;
  long long figureFrame = 0;
  int slopeY = 0;
  double maxAngle = 0.0;
  std::string units;
  // clang-format off
  visible.add_options()
    ("help,h", "show this help")
    ("var", po::value(&opt.variable), "pressure variable (netCDF) or dataset path (HDF5); may be omitted when the file has one pressure-like variable")
    ("dims", po::value(&opt.dims), "dimension roles in stored order, e.g. time,z,x (netCDF and HDF5), when the names do not tell")
    ("sigma-n", po::value(&sigmaNText), "applied normal stress: a number in Pa or with a unit ('2.4 MPa', '2400 kPa'); default: the file's sigma_n attribute or variable")
    ("units", po::value(&units), "units of the pressure values (Pa, kPa, MPa, bar, ...), overriding the file's; a variable without units is read as Pa with a warning")
    ("tolerance", po::value(&opt.tolerance)->default_value(kDefaultTolerance), "liquefied when sigma_n - best <= tolerance * sigma_n (relative; 0 is the strict best >= sigma_n); the default is measured, see docs/physics.md")
    ("frames", po::value(&opt.frames), "frames to analyse: N, A:B (half-open), A: or :B; negative counts from the end")
    ("criteria", po::value(&opt.criteria), criteriaHelp.c_str())
    ("slope", po::value(&opt.slope)->default_value(1), "surface slope bound K: rows the surface may climb per column along x")
    ("slope-y", po::value(&slopeY), "3D: slope bound along y (default: --slope)")
    ("max-angle", po::value(&maxAngle), "surface slope as a maximum angle in degrees, converted to K with the grid spacing (overrides --slope)")
    ("mask", po::value(&opt.mask)->default_value("impassable"), "masked cells for surfaces: impassable, row-mean (take the row's mean) or fill:VALUE (Pa)")
    ("decide", po::bool_switch(&opt.decide), "surface criterion as a decision: cheap bounds prove liquefied / not liquefied, the exact search runs only when they cannot (its record then has certificate and bounds, and best_average only when searched)")
    ("periodic", po::value(&opt.periodic), "yes|no: the layer wraps around along x (and y); no: side walls, surfaces run wall to wall (default: the file's `periodic` attribute, else yes)")
    ("json", po::value(&opt.json), "write the results as JSON to FILE (- for stdout; then no table)")
    ("out", po::value(&opt.out), "write every criterion's record per frame as CF netCDF-4 to FILE.nc")
    ("figure", po::value(&opt.figure), "draw one frame (map, sigma_n contour, best plane and surface, profile) to FILE.svg")
    ("figure-frame", po::value(&figureFrame), "frame drawn by --figure (default: the frame with the highest planar margin)")
    ("quiet,q", po::bool_switch(&opt.quiet), "no table on stdout")
    ("isolate", po::bool_switch(&opt.isolate), "read and analyse in a child process with a time and memory limit (for services handling untrusted files: a crash or hang in a library becomes a one-line error)")
    ("isolate-seconds", po::value(&opt.limits.seconds)->default_value(600.0), "--isolate: wall-clock limit (s)")
    ("isolate-memory", po::value(&opt.limits.bytes)->default_value(0.0), "--isolate: address-space limit in bytes (0: half the physical memory)");
  // clang-format on
  const po::variables_map vm = parseCommandLine(argc, argv, visible, "input", opt.input, "analyze");
  if (vm.count("help")) {
    std::cout << visible << "\n";
    return 0;
  }
  if (opt.input.empty())
    throw InputError("analyze: no INPUT file given (see liqcrit analyze --help)");
  if (vm.count("sigma-n")) opt.sigmaN = io::parsePressure(sigmaNText, "--sigma-n");
  if (vm.count("figure-frame")) opt.figureFrame = figureFrame;
  if (vm.count("slope-y")) opt.slopeY = slopeY;
  if (vm.count("max-angle")) opt.maxAngle = maxAngle;
  if (vm.count("units")) {
    io::pressureUnitFactor(units, "--units");  // refuses a unit it cannot convert
    opt.units = units;
  }
  if (!(opt.tolerance >= 0.0 && opt.tolerance < 1.0))
    throw InputError("--tolerance " + fmt(opt.tolerance) +
                     ": must be in [0, 1) (a fraction of sigma_n)");
  if (!opt.periodic.empty() && opt.periodic != "yes" && opt.periodic != "no")
    throw InputError("--periodic '" + opt.periodic + "': expected yes or no");
  if (!opt.figure.empty() &&
      (opt.figure.size() < 4 || opt.figure.substr(opt.figure.size() - 4) != ".svg"))
    throw InputError("--figure " + opt.figure +
                     ": only .svg figures are written (name it FILE.svg)");
  for (const auto& [option, path] : {std::pair<const char*, const std::string&>{"--json", opt.json},
                                     {"--out", opt.out},
                                     {"--figure", opt.figure}})
    if (!path.empty()) checkOutputPath(option, path);

  for (const auto& [option, path] : {std::pair<const char*, const std::string&>{"--json", opt.json},
                                     {"--out", opt.out},
                                     {"--figure", opt.figure}})
    refuseOverwritingInput(option, path, opt.input);

  if (opt.isolate) {
    if (!(opt.limits.seconds > 0.0 && opt.limits.seconds < 1e7))
      throw InputError("--isolate-seconds: expected a positive number of seconds");
    if (!(opt.limits.bytes >= 0.0)) throw InputError("--isolate-memory: expected bytes >= 0");
    const int code = forkIsolated(opt.limits, opt.input);
    if (code >= 0) return code;  // the parent: the child did the work
  }

  io::ReadOptions ro;
  ro.variable = opt.variable;
  ro.dims = splitList(opt.dims);
  ro.units = opt.units;
  if (!opt.periodic.empty()) ro.periodic = opt.periodic == "yes";
  std::unique_ptr<io::FrameSource> src = io::openFrames(opt.input, ro);
  for (const std::string& w : src->warnings())
    std::fprintf(stderr, "liqcrit analyze: warning: %s\n", w.c_str());
  const Grid& grid = src->grid();
  const FrameRange range = opt.frames.empty() ? FrameRange{0, src->frameCount()}
                                              : parseFrameRange(opt.frames, src->frameCount());
  if (opt.figureFrame && !opt.figure.empty() &&
      (*opt.figureFrame < static_cast<long long>(range.begin) ||
       *opt.figureFrame >= static_cast<long long>(range.end)))
    throw InputError("--figure-frame " + std::to_string(*opt.figureFrame) +
                     ": not among the analysed frames (" + std::to_string(range.begin) + " to " +
                     std::to_string(range.end - 1) + ")");
  CriteriaOptions co;
  co.surface = surfaceOptions(opt);
  co.decide = opt.decide;
  std::vector<std::unique_ptr<Criterion>> owned =
      makeCriteria(selectCriteria(opt.criteria, grid.rank()), grid, co);
  std::vector<const Criterion*> criteria;
  for (const auto& c : owned) criteria.push_back(c.get());
  // Validate sigma_n for every selected frame before any work.
  std::vector<double> sigmaNs;
  for (std::size_t k = range.begin; k < range.end; ++k)
    sigmaNs.push_back(frameSigmaN(opt, *src, k));

  std::optional<OutputFile> jsonFile, ncFile, figureFile;
  std::ostream* jsonStream = nullptr;
  if (opt.json == "-") {
    jsonStream = &std::cout;
    opt.quiet = true;
  } else if (!opt.json.empty()) {
    jsonFile.emplace("--json", opt.json);
    jsonStream = &jsonFile->stream();
  }
  std::unique_ptr<JsonWriter> js;
  if (jsonStream) {
    js = std::make_unique<JsonWriter>(*jsonStream);
    js->beginObject();
    js->key("liqcrit_schema").value("results");
    js->key("liqcrit_schema_version").value(io::kResultsSchemaVersion);
    js->key("input").value(src->path());
    js->key("variable").value(src->variable());
    js->key("format").value(src->format());
    js->key("rank").value(grid.rank());
    js->key("shape").array(grid.rank() == 2
                               ? std::vector<int>{int(grid.nz()), int(grid.nx())}
                               : std::vector<int>{int(grid.nz()), int(grid.ny()), int(grid.nx())});
    js->key("periodic").value(grid.x.periodic);
    js->key("tolerance").value(opt.tolerance);
    js->key("criteria").beginArray();
    for (const Criterion* c : criteria) js->value(c->name());
    js->endArray();
    js->key("frames").beginArray();
  }

  std::unique_ptr<io::ResultsWriter> nc;
  if (!opt.out.empty()) {
    io::ResultsWriterOptions wo;
    wo.source = src->path();
    wo.variable = src->variable();
    wo.tolerance = opt.tolerance;
    wo.history = "liqcrit";
    for (int a = 0; a < argc; ++a) wo.history += std::string(" ") + argv[a];
    ncFile.emplace("--out", opt.out);
    nc = std::make_unique<io::ResultsWriter>(ncFile->writePath(), grid, criteria, wo);
  }

  std::optional<Table> table;
  if (!opt.quiet && !sigmaNs.empty())
    table.emplace(std::cout, criteria, sigmaNs.front(), opt.tolerance);
  const bool progress = isatty(STDERR_FILENO) && range.end - range.begin > 50;
  std::optional<FrameReport> figureReport;
  std::vector<double> figureValues;
  const CriterionContext base{0.0, opt.tolerance};
  for (std::size_t k = range.begin; k < range.end; ++k) {
    Frame frame = src->read(k);
    FrameReport r;
    r.index = k;
    r.time = frame.time;
    r.sigmaN = sigmaNs[k - range.begin];
    r.tolerance = opt.tolerance;
    r.criteria = criteria;
    const FieldView view = frame.view(grid);
    if (countValid(view) == 0)
      throw InputError(src->path() + ": variable " + src->variable() + ", frame " +
                       std::to_string(k) + ": every cell is missing");
    CriterionContext ctx = base;
    ctx.sigmaN = r.sigmaN;
    r.records = evaluateCriteria(owned, view, ctx);
    if (table) {
      table->row(r);
      checkStdout();
    }
    if (js) {
      writeJsonFrame(*js, grid, r);
      js->flush();
      if (jsonFile) jsonFile->check();
      if (opt.json == "-") checkStdout();
    }
    if (nc) nc->append({r.index, r.time, r.sigmaN}, r.records);
    const CriterionRecord* plane = r.find("planar");
    const bool wanted =
        opt.figureFrame
            ? static_cast<long long>(k) == *opt.figureFrame
            : (!figureReport || (plane && plane->margin > figureReport->find("planar")->margin));
    if (!opt.figure.empty() && wanted) {
      figureReport = r;
      figureValues = std::move(frame.values);  // the frame is not read after this
    }
    if (progress && (k - range.begin) % 100 == 0)
      std::fprintf(stderr, "\ranalyze: frame %zu of %zu", k - range.begin + 1,
                   range.end - range.begin);
  }
  if (progress) std::fprintf(stderr, "\n");
  if (table) {
    table->summary();
    checkStdout();
  }
  if (js) {
    js->endArray();
    js->endObject();
    js->flush();
    if (jsonFile) jsonFile->commit();
    if (opt.json == "-") checkStdout();
  }
  if (nc) {
    nc->close();
    ncFile->commit();
  }
  if (!opt.figure.empty() && figureReport) {
    FigureInput fi{&grid, FieldView{&grid, figureValues.data()}, &*figureReport, src->path(),
                   src->variable()};
    figureFile.emplace("--figure", opt.figure);
    writeFigureSvg(figureFile->stream(), fi);
    figureFile->commit();
  }
  return 0;
}

}  // namespace liqcrit::app
