// `liqcrit analyze INPUT`: reads pressure maps frame by frame and reports the criterion's
// metrics (design sections 3 and 5) as a table, JSON, netCDF and a figure.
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
#include "json_writer.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/io/results_writer.hpp"
#include "liqcrit/planar.hpp"
#include "liqcrit/surface.hpp"
#ifdef LIQCRIT_HAVE_SURFACE3D
#include "liqcrit/surface3d.hpp"
#endif

namespace po = boost::program_options;

namespace liqcrit::app {

namespace {

std::string fmt(double v, int precision = 6);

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
  std::string criteria;  // empty: defaults by rank
  int slope = 1;
  std::optional<int> slopeY;
  std::optional<double> maxAngle;
  std::string mask = "impassable";
  bool decide = false;
};

struct Criteria {
  bool planar = true, surface = false, arc = false, percolation = false;
};

// The planar profile is always computed (every output and every bound uses it); the list picks
// the others. "all" means every criterion defined for the map's rank (arc length: 2D only).
Criteria parseCriteria(const std::string& list, int rank) {
  Criteria c;
  if (list.empty()) {
    c.surface = c.percolation = true;
    return c;
  }
  for (const std::string& item : splitList(list)) {
    if (item == "planar") {
      continue;
    } else if (item == "surface") {
      c.surface = true;
    } else if (item == "arc") {
      if (rank == 3)
        throw InputError("--criteria arc: the arc-length average is defined for 2D maps only");
      c.arc = true;
    } else if (item == "percolation") {
      c.percolation = true;
    } else if (item == "all") {
      c.surface = c.percolation = true;
      c.arc = rank == 2;
    } else {
      throw InputError("--criteria: unknown criterion '" + item +
                       "' (expected planar, surface, arc, percolation or all)");
    }
  }
  return c;
}

SurfaceOptions surfaceOptions(const AnalyzeOptions& opt) {
  SurfaceOptions so;
  so.slope = opt.slope;
  so.slopeY = opt.slopeY;
  so.maxAngleDeg = opt.maxAngle;
  // Periodicity comes from the grid's axes (the reader applies --periodic to them).
  if (opt.mask == "impassable") {
    so.mask = MaskPolicy::Impassable;
  } else if (opt.mask == "row-mean") {
    so.mask = MaskPolicy::FillRowMean;
  } else if (opt.mask.rfind("fill:", 0) == 0) {
    so.mask = MaskPolicy::FillValue;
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

std::string fmt(double v, int precision) {
  if (!std::isfinite(v)) return "-";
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

void writeTableHeader(std::ostream& os, const Criteria& c) {
  os << std::left << std::setw(7) << "frame" << std::setw(12) << "time_s" << std::setw(12)
     << "sigma_n" << std::setw(13) << "mean" << std::setw(13) << "max" << std::setw(13)
     << "plane_best" << std::setw(11) << "plane_z" << std::setw(10) << "margin" << std::setw(10)
     << "plane_liq";
  if (c.surface)
    os << std::setw(13) << "surf_best" << std::setw(4) << "K" << std::setw(10) << "surf_liq";
  if (c.arc) os << std::setw(13) << "arc_best";
  if (c.percolation) os << "percolates";
  os << "\n";
}

void writeTableRow(std::ostream& os, const FrameReport& r) {
  os << std::left << std::setw(7) << r.index << std::setw(12) << (r.time ? fmt(*r.time) : "-")
     << std::setw(12) << fmt(r.sigmaN) << std::setw(13) << fmt(r.basic.mean) << std::setw(13)
     << fmt(r.basic.max) << std::setw(13) << fmt(r.planar.bestAverage) << std::setw(11)
     << fmt(r.planar.bestZ, 4) << std::setw(10) << fmt(r.planar.margin, 3) << std::setw(10)
     << (r.planar.liquefied ? "yes" : "no");
  if (r.decision) {
    const double v = r.decision->surface ? r.decision->surface->average : kMissing;
    os << std::setw(13) << fmt(v) << std::setw(4) << "-" << std::setw(10)
       << (r.decision->liquefied ? "yes" : "no");
  } else if (r.surface) {
    os << std::setw(13) << fmt(r.surface->average) << std::setw(4) << r.surface->slope
       << std::setw(10) << (r.surfaceLiquefied() ? "yes" : "no");
  }
  if (r.arc) os << std::setw(13) << fmt(r.arc->average);
  if (r.percolation) os << (r.percolation->percolates ? "yes" : "no");
  os << "\n";
}

void writeJsonSurface(JsonWriter& js, const SurfaceResult& s, double sigmaN) {
  js.key("admissible").value(s.admissible);
  js.key("best_average").value(s.average);
  js.key("projected_average").value(s.projectedAverage);
  js.key("liquefied").value(surfaceLiquefied(s, sigmaN));
  js.key("margin").value(surfaceMargin(s, sigmaN));
  js.key("objective").value(s.objective);
  js.key("slope").value(s.slope);
  js.key("slope_angle_deg").value(s.slopeAngleDeg);
  if (s.slopeY > 0 || s.slopeAngleYDeg > 0) {
    js.key("slope_y").value(s.slopeY);
    js.key("slope_angle_y_deg").value(s.slopeAngleYDeg);
  }
  js.key("periodic").value(s.periodic);
  js.key("algorithm").value(s.algorithm);
  js.key("filled_cells").value(s.filledCells);
  js.key("rows").array(s.rows);
  js.key("z").array(s.z);
}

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
  js.key("valid_cells").value(r.basic.validCells);
  js.key("mean").value(r.basic.mean);
  js.key("max").value(r.basic.max);
  js.key("max_at").beginObject();
  js.key("z").value(g.z.centres[r.basic.maxK]);
  if (g.rank() == 3) js.key("y").value(g.y.centres[r.basic.maxJ]);
  js.key("x").value(g.x.centres[r.basic.maxI]);
  js.endObject();
  js.key("planar").beginObject();
  js.key("best_average").value(r.planar.bestAverage);
  js.key("best_row").value(r.planar.bestRow);
  js.key("best_z").value(r.planar.bestZ);
  js.key("liquefied").value(r.planar.liquefied);
  js.key("margin").value(r.planar.margin);
  js.key("intervals").beginArray();
  for (const auto& iv : r.planar.intervals) js.array(std::vector<double>{iv.begin, iv.end});
  js.endArray();
  js.key("profile").array(r.planar.profile);
  js.endObject();
  if (r.surface) {
    js.key("surface").beginObject();
    writeJsonSurface(js, *r.surface, r.sigmaN);
    js.endObject();
  } else if (r.decision) {
    const Decision& d = *r.decision;
    js.key("surface").beginObject();
    js.key("decided").value(d.decided);
    js.key("liquefied").value(d.liquefied);
    js.key("certificate").value(d.certificate);
    js.key("lower_bound").value(d.lowerBound);
    js.key("upper_bound").value(d.upperBound);
    if (d.surface) writeJsonSurface(js, *d.surface, r.sigmaN);
    js.endObject();
  }
  if (r.arc) {
    js.key("arc").beginObject();
    writeJsonSurface(js, *r.arc, r.sigmaN);
    js.endObject();
  }
  if (r.percolation) {
    js.key("percolation").beginObject();
    js.key("percolates").value(r.percolation->percolates);
    js.key("cells_at_or_above_sigma_n").value(r.percolation->cellsInSet);
    js.endObject();
  }
  js.endObject();
}

io::FrameResults toResults(const FrameReport& r) {
  io::FrameResults o;
  o.index = r.index;
  o.time = r.time;
  o.sigmaN = r.sigmaN;
  o.layerMean = r.basic.mean;
  o.pMax = r.basic.max;
  o.planarBest = r.planar.bestAverage;
  o.planarBestZ = r.planar.bestZ;
  o.planarMargin = r.planar.margin;
  o.planarLiquefied = r.planar.liquefied;
  o.profile = &r.planar.profile;
  if (r.surface) {
    o.surfaceBest = r.surface->average;
    o.surfaceMargin = surfaceMargin(*r.surface, r.sigmaN);
    o.surfaceLiquefied = r.surfaceLiquefied();
    o.surfaceSlope = r.surface->slope;
    o.surfaceRows = &r.surface->rows;
  }
  return o;
}

}  // namespace

int runAnalyze(int argc, char** argv) {
  AnalyzeOptions opt;
  po::options_description visible(
      "usage: liqcrit analyze INPUT [options]\n\n"
      "Reads pressure maps (netCDF, HDF5 or CSV; excess pore pressure in Pa, arrays [time][z][x]\n"
      "or [time][z][y][x]) and reports, frame by frame, how close the layer is to liquefaction:\n"
      "layer mean, maximum, the planar profile <P>_h(z) with its best plane and the z-intervals\n"
      "where it reaches sigma_n, and the exact best separating surface within a slope bound\n"
      "(the maximum of the projected average over surfaces with at most K rows of climb per\n"
      "column, closing across the periodic boundary; 3D by minimum cut).\n\noptions");
  double sigmaN = 0.0;
  long long figureFrame = 0;
  int slopeY = 0;
  double maxAngle = 0.0;
  // clang-format off
  visible.add_options()
    ("help,h", "show this help")
    ("var", po::value(&opt.variable), "pressure variable (netCDF) or dataset path (HDF5); may be omitted when the file has one pressure-like variable")
    ("dims", po::value(&opt.dims), "dimension roles of an unlabelled HDF5 dataset, e.g. time,z,x")
    ("sigma-n", po::value(&sigmaN), "applied normal stress in Pa (default: the file's sigma_n attribute or variable)")
    ("frames", po::value(&opt.frames), "frames to analyse: N, A:B (half-open), A: or :B; negative counts from the end")
    ("criteria", po::value(&opt.criteria), "comma list of planar, surface, arc, percolation, all (default: planar,surface,percolation)")
    ("slope", po::value(&opt.slope)->default_value(1), "surface slope bound K: rows the surface may climb per column along x")
    ("slope-y", po::value(&slopeY), "3D: slope bound along y (default: --slope)")
    ("max-angle", po::value(&maxAngle), "surface slope as a maximum angle in degrees, converted to K with the grid spacing (overrides --slope)")
    ("mask", po::value(&opt.mask)->default_value("impassable"), "masked cells for surfaces: impassable, row-mean (take the row's mean) or fill:VALUE (Pa)")
    ("decide", po::bool_switch(&opt.decide), "surface criterion as a decision only: cheap bounds prove liquefied / not liquefied, the exact search runs only when they cannot")
    ("periodic", po::value(&opt.periodic), "yes|no: the layer wraps around along x (and y); no: side walls, surfaces run wall to wall (default: the file's `periodic` attribute, else yes)")
    ("json", po::value(&opt.json), "write the results as JSON to FILE (- for stdout; then no table)")
    ("out", po::value(&opt.out), "write per-frame profiles and metrics as CF netCDF to FILE.nc")
    ("figure", po::value(&opt.figure), "draw one frame (map, sigma_n contour, best plane, profile) to FILE.svg")
    ("figure-frame", po::value(&figureFrame), "frame drawn by --figure (default: the frame with the highest planar margin)")
    ("quiet,q", po::bool_switch(&opt.quiet), "no table on stdout");
  // clang-format on
  const po::variables_map vm = parseCommandLine(argc, argv, visible, "input", opt.input, "analyze");
  if (vm.count("help")) {
    std::cout << visible << "\n";
    return 0;
  }
  if (opt.input.empty())
    throw InputError("analyze: no INPUT file given (see liqcrit analyze --help)");
  if (vm.count("sigma-n")) opt.sigmaN = sigmaN;
  if (vm.count("figure-frame")) opt.figureFrame = figureFrame;
  if (vm.count("slope-y")) opt.slopeY = slopeY;
  if (vm.count("max-angle")) opt.maxAngle = maxAngle;
  if (!opt.periodic.empty() && opt.periodic != "yes" && opt.periodic != "no")
    throw InputError("--periodic '" + opt.periodic + "': expected yes or no");

  io::ReadOptions ro;
  ro.variable = opt.variable;
  ro.dims = splitList(opt.dims);
  if (!opt.periodic.empty()) ro.periodic = opt.periodic == "yes";
  std::unique_ptr<io::FrameSource> src = io::openFrames(opt.input, ro);
  const Grid& grid = src->grid();
  const FrameRange range = opt.frames.empty() ? FrameRange{0, src->frameCount()}
                                              : parseFrameRange(opt.frames, src->frameCount());
  const Criteria crit = parseCriteria(opt.criteria, grid.rank());
  SurfaceOptions so = surfaceOptions(opt);
  SurfaceOptions arcOptions = so;
  arcOptions.objective = SurfaceObjective::ArcLength;
  std::optional<GraphSurfaceSearch2D> search2D, arc2D;
  if (grid.rank() == 2 && crit.surface && !opt.decide) search2D.emplace(so);
  if (crit.arc) arc2D.emplace(arcOptions);
  // Validate sigma_n for every selected frame before any work.
  std::vector<double> sigmaNs;
  for (std::size_t k = range.begin; k < range.end; ++k)
    sigmaNs.push_back(frameSigmaN(opt, *src, k));

  std::ofstream jsonFile;
  std::ostream* jsonStream = nullptr;
  if (opt.json == "-") {
    jsonStream = &std::cout;
    opt.quiet = true;
  } else if (!opt.json.empty()) {
    jsonFile.open(opt.json);
    if (!jsonFile) throw InputError("--json " + opt.json + ": cannot open for writing");
    jsonStream = &jsonFile;
  }
  std::unique_ptr<JsonWriter> js;
  if (jsonStream) {
    js = std::make_unique<JsonWriter>(*jsonStream);
    js->beginObject();
    js->key("input").value(src->path());
    js->key("variable").value(src->variable());
    js->key("format").value(src->format());
    js->key("rank").value(grid.rank());
    js->key("shape").array(grid.rank() == 2
                               ? std::vector<int>{int(grid.nz()), int(grid.nx())}
                               : std::vector<int>{int(grid.nz()), int(grid.ny()), int(grid.nx())});
    js->key("periodic").value(grid.x.periodic);
    js->key("frames").beginArray();
  }

  std::unique_ptr<io::ResultsWriter> nc;
  if (!opt.out.empty()) {
    io::ResultsWriterOptions wo;
    wo.source = src->path();
    wo.variable = src->variable();
    wo.withSurface = crit.surface && !opt.decide;
    wo.history = "liqcrit";
    for (int a = 0; a < argc; ++a) wo.history += std::string(" ") + argv[a];
    nc = std::make_unique<io::ResultsWriter>(opt.out, grid, wo);
  }

  if (!opt.quiet) writeTableHeader(std::cout, crit);
  const bool progress = isatty(STDERR_FILENO) && range.end - range.begin > 50;
  std::optional<FrameReport> figureReport;
  std::vector<double> figureValues;
  for (std::size_t k = range.begin; k < range.end; ++k) {
    Frame frame = src->read(k);
    FrameReport r;
    r.index = k;
    r.time = frame.time;
    r.sigmaN = sigmaNs[k - range.begin];
    const FieldView view = frame.view(grid);
    r.basic = computeBasicMetrics(view);
    if (r.basic.validCells == 0)
      throw InputError(src->path() + ": variable " + src->variable() + ", frame " +
                       std::to_string(k) + ": every cell is missing");
    r.planar = computePlanar(view, r.sigmaN);
    if (crit.surface) {
      if (grid.rank() == 2) {
        if (opt.decide)
          r.decision = decide(view, r.sigmaN, so);
        else
          r.surface = search2D->run(view);
      } else {
#ifdef LIQCRIT_HAVE_SURFACE3D
        if (opt.decide)
          r.decision = decide3D(view, r.sigmaN, so);
        else
          r.surface = searchSurface3D(view, so);
#else
        throw InputError("--criteria surface: 3D surfaces need the liqcrit_surface3d target");
#endif
      }
    }
    if (arc2D) r.arc = arc2D->run(view);
    if (crit.percolation) r.percolation = percolates(view, r.sigmaN);
    if (!opt.quiet) writeTableRow(std::cout, r);
    if (js) {
      writeJsonFrame(*js, grid, r);
      js->flush();
    }
    if (nc) nc->append(toResults(r));
    const bool wanted = opt.figureFrame
                            ? static_cast<long long>(k) == *opt.figureFrame
                            : (!figureReport || r.planar.margin > figureReport->planar.margin);
    if (!opt.figure.empty() && wanted) {
      figureReport = r;
      figureValues = std::move(frame.values);  // the frame is not read after this
    }
    if (progress && (k - range.begin) % 100 == 0)
      std::fprintf(stderr, "\ranalyze: frame %zu of %zu", k - range.begin + 1,
                   range.end - range.begin);
  }
  if (progress) std::fprintf(stderr, "\n");
  if (js) {
    js->endArray();
    js->endObject();
    js->flush();
  }
  if (nc) nc->close();
  if (!opt.figure.empty()) {
    if (!figureReport)
      throw InputError("--figure-frame " + std::to_string(*opt.figureFrame) +
                       ": not among the analysed frames");
    FigureInput fi{&grid, FieldView{&grid, figureValues.data()}, &*figureReport, src->path(),
                   src->variable()};
    writeFigureSvg(opt.figure, fi);
  }
  return 0;
}

}  // namespace liqcrit::app
