// `liqcrit analyze INPUT`: the command line of liqcrit::analysis (liqcrit/analysis/analysis.hpp):
// reads pressure maps frame by frame and writes, for every criterion of the list, its record.
#include <boost/program_options.hpp>
#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#endif
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

#include "command_line.hpp"
#include "commands.hpp"
#include "isolate.hpp"
#include "liqcrit/analysis/analysis.hpp"
#include "liqcrit/criteria.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"

namespace po = boost::program_options;

static_assert(liqcrit::kDefaultTolerance == 0.04, "--help prints the default tolerance as 0.04");

namespace liqcrit::app {
namespace {

#if defined(__GLIBC__)
void* heapPad = nullptr;  // see adviseHugePagesInHeap; kept for the life of the process

// Asks the kernel for transparent huge pages (2 MiB) in the next `bytes` of the heap, where the
// frame, the criteria's workspaces and the readers' buffers will lie. On a virtual machine a first
// touch of a 4 KiB page costs several us, and a 1024^2 map touches thousands of them; a huge page
// is one fault (docs/surfaces.md, "One-shot analyze"). Only address space is reserved: memory is
// committed as it is touched, in 2 MiB steps. Where THP is off, or the block does not come from
// the heap, madvise changes nothing and the run is as before. Needs the mallopt thresholds below
// (blocks from the heap, kept there after free).
void adviseHugePagesInHeap(std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  // Under an address-space limit (--isolate) the heap keeps the reserved range after free: an
  // eighth of the limit at most, so that a large map's own blocks still fit.
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    bytes = std::min<std::size_t>(bytes, static_cast<std::size_t>(limit.rlim_cur / 8));
  void* probe = std::malloc(bytes);
  if (probe == nullptr) return;
  const auto start = reinterpret_cast<std::uintptr_t>(probe);
  const std::uintptr_t first = (start + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (start + bytes) & ~(kHuge - 1);
  std::free(probe);  // back to the top of the heap, not to the system (M_TRIM_THRESHOLD)
  if (last <= first) return;
  if (madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE) != 0) return;
  // The next blocks would start at `start`, in a 2 MiB range that already has 4 KiB pages: a
  // block that ends at `first` (never used, never touched beyond its header) moves them there.
  const std::size_t gap = first - start;
  if (gap > 4 * sizeof(void*)) heapPad = std::malloc(gap - 2 * sizeof(void*));
}
#endif

}  // namespace

int runAnalyze(int argc, char** argv) {
  analysis::AnalysisOptions opt;
  IsolateLimits limits;
  bool isolate = false;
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
  std::string units, coarseGrainText = "none";
  Seconds isolateSeconds{limits.seconds};
  // clang-format off
  visible.add_options()
    ("help,h", "show this help")
    ("var", po::value(&opt.variable), "pressure variable (netCDF) or dataset path (HDF5); may be omitted when the file has one pressure-like variable")
    ("dims", po::value(&opt.dims), "dimension roles in stored order, e.g. time,z,x (netCDF and HDF5), when the names do not tell")
    ("sigma-n", po::value(&sigmaNText), "applied normal stress: a number in Pa or with a unit ('2.4 MPa', '2400 kPa'); default: the file's sigma_n attribute or variable")
    ("units", po::value(&units), "units of the pressure values (Pa, kPa, MPa, bar, ...), overriding the file's; a variable without units is read as Pa with a warning")
    ("tolerance", po::value(&opt.tolerance)->default_value(kDefaultTolerance, "0.04"), "liquefied when sigma_n - best <= tolerance * sigma_n (relative; 0 is the strict best >= sigma_n); the default is measured, see docs/physics.md")
    ("frames", po::value(&opt.frames), "frames to analyse: N, A:B (half-open), A: or :B; negative counts from the end")
    ("criteria", po::value(&opt.criteria), criteriaHelp.c_str())
    ("slope", po::value(&opt.slope)->default_value(1), "surface slope bound K: rows the surface may climb per column along x")
    ("slope-y", po::value(&slopeY), "3D: slope bound along y (default: --slope)")
    ("max-angle", po::value(&maxAngle), "surface slope as a maximum angle in degrees, converted to K with the grid spacing (overrides --slope)")
    ("mask", po::value(&opt.mask)->default_value("impassable"), "masked cells for surfaces: impassable, row-mean (take the row's mean) or fill:VALUE (Pa)")
    ("coarse-grain", po::value(&coarseGrainText)->default_value("none"), "none|model|LENGTH: the scale the criteria read each map at, filtered in z only; model: the simulator's own operator, the pressure the grains feel across a level (1-2-1 in z; a liqcrit simulate run with a grid fluid only); LENGTH: a tent in z of that full width at half maximum, in m or with a unit ('4 mm'), for any map (docs/physics.md section 3.7)")
    ("decide", po::bool_switch(&opt.decide), "surface criterion as a decision: cheap bounds prove liquefied / not liquefied, the exact search runs only when they cannot (its record then has certificate and bounds, and best_average only when searched)")
    ("periodic", po::value(&opt.periodic), "yes|no: the layer wraps around along x (and y); no: side walls, surfaces run wall to wall (default: the file's `periodic` attribute, else no: a map that does not say it wraps around is bounded)")
    ("json", po::value(&opt.json), "write the results as JSON to FILE (- for stdout; then no table)")
    ("out", po::value(&opt.out), "write every criterion's record per frame as CF netCDF-4 to FILE.nc")
    ("figure", po::value(&opt.figure), "draw one frame (map, sigma_n contour, best plane and surface, profile) to FILE.svg")
    ("figure-frame", po::value(&figureFrame), "frame drawn by --figure (default: the frame with the highest planar margin)")
    ("quiet,q", po::bool_switch(&opt.quiet), "no table on stdout")
    ("isolate", po::bool_switch(&isolate), "read and analyse in a child process with a time and memory limit (for services handling untrusted files: a crash or hang in a library becomes a one-line error)")
    ("isolate-seconds", po::value(&isolateSeconds)->default_value(Seconds{600.0}, "600 s"), "--isolate: wall-clock limit (seconds, or with a unit: '10 min')")
    ("isolate-memory", po::value(&limits.bytes)->default_value(0.0), "--isolate: address-space limit in bytes (0: half the physical memory)");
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
  if (vm.count("units")) opt.units = units;
  opt.coarseGrain = io::parseCoarseGrain(coarseGrainText, "--coarse-grain");
  limits.seconds = isolateSeconds.value;
  for (int a = 0; a < argc; ++a) opt.history += std::string(a ? " " : "liqcrit ") + argv[a];
  opt.validate();
  if (isolate) {
    if (!(limits.seconds > 0.0 && limits.seconds < 1e7))
      throw InputError("--isolate-seconds: expected a positive number of seconds");
    if (!(limits.bytes >= 0.0)) throw InputError("--isolate-memory: expected bytes >= 0");
    const int code = forkIsolated(limits, opt.input);
    if (code >= 0) return code;  // the parent: the child did the work
  }

#if defined(__GLIBC__)
  // Large blocks from the heap, kept there after they are freed: a criterion's workspace then
  // reuses the pages an earlier one released (the percolation's search, the surface copy of the
  // second frame) instead of faulting in fresh ones, which on a virtual machine costs several us
  // a page (docs/surfaces.md, "One-shot analyze"). The live set, not this, bounds the memory.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  adviseHugePagesInHeap(std::size_t{128} << 20);
#endif
  return analysis::analyzeFile(opt);
}

}  // namespace liqcrit::app
