// `liqcrit simulate SCENE.ini [--set section.key=value ...] [--out RUN.nc]`: the reference
// simulator. Reads the scene, prepares (or loads) the packing, shears, writes the run file.
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "command_line.hpp"
#include "commands.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/output_file.hpp"
#include "liqcrit/io/output_paths.hpp"
#include "liqcrit/io/run_reader.hpp"
#include "liqcrit/io/run_writer.hpp"
#include "liqcrit/io/text_file.hpp"
#include "liqcrit/sim/checkpoint.hpp"
#include "liqcrit/sim/fluid/world_stage.hpp"
#include "liqcrit/sim/fluid_stage.hpp"
#include "liqcrit/sim/inertial_number.hpp"
#include "liqcrit/sim/packing.hpp"
#include "liqcrit/sim/protocol.hpp"
#include "liqcrit/sim/run_checkpoint.hpp"
#include "liqcrit/sim/run_file.hpp"
#include "liqcrit/sim/scene_def.hpp"
#include "liqcrit/sim/velocity_profile.hpp"
#include "liqcrit/sim/world.hpp"

namespace liqcrit::app {

namespace {
// SIGINT / SIGTERM (a cluster's wall-time limit) / SIGHUP: stop at the next progress check, close
// the run file cleanly and exit with 128 + the signal.
volatile std::sig_atomic_t gStopSignal = 0;
extern "C" void onStopSignal(int sig) {
  gStopSignal = sig;
}
const char* signalName(int sig) {
  return sig == SIGINT    ? "SIGINT"
         : sig == SIGTERM ? "SIGTERM"
         : sig == SIGHUP  ? "SIGHUP"
                          : "a signal";
}
}  // namespace

namespace {

namespace po = boost::program_options;
using Clock = std::chrono::steady_clock;

std::string clockText(double seconds) {
  char buf[32];
  const long s = static_cast<long>(seconds + 0.5);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

// Progress on stderr: redrawn twice a second on a terminal, one line a minute otherwise.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  void update(const char* phase, double t, double total, std::uint64_t steps, std::size_t grains) {
    if (quiet_) return;
    const Clock::time_point now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (tty_ ? 0.5 : 60.0)) return;
    const double rate = static_cast<double>(steps - lastSteps_) / since;
    last_ = now;
    lastSteps_ = steps;
    const double dtPerStep = steps > 0 ? t / static_cast<double>(steps) : 0.0;
    const double left = rate > 0 && dtPerStep > 0 ? (total - t) / dtPerStep / rate : 0.0;
    std::fprintf(stderr, "%s%s t = %.4g / %.4g s  %.0f steps/s  %.3g particle-steps/s  left %s%s",
                 tty_ ? "\r" : "", phase, t, total, rate, rate * static_cast<double>(grains),
                 total > 0 ? clockText(left).c_str() : "?", tty_ ? "   " : "\n");
    dirty_ = tty_;
  }
  void reset(std::uint64_t steps) {
    lastSteps_ = steps;
    last_ = Clock::now();
  }
  void done() {
    if (dirty_) std::fputc('\n', stderr);
    dirty_ = false;
  }

 private:
  bool quiet_, tty_, dirty_ = false;
  Clock::time_point last_ = Clock::now();
  std::uint64_t lastSteps_ = 0;
};

class Observer : public sim::ShearObserver {
 public:
  Observer(sim::RunFile* file, Progress& progress, double duration)
      : file_(file), progress_(progress), duration_(duration) {}
  void series(const sim::World& w, const sim::SeriesRecord& r) override {
    // The profile's sample first: the run file's inertial_number reads it.
    if (profile_) profile_->sample(w, r.time >= 0.5 * duration_);
    if (file_) file_->series(w, r);
    if (r.time >= 0.5 * duration_) {
      muSum_ += r.mu_a;
      ++muCount_;
    }
    last_ = r;
  }
  void frame(sim::World& w, double t) override {
    if (file_) file_->frame(w, t);
  }
  bool progress(const sim::World& w, double t, const sim::ShearCursor& c) override {
    progress_.update("shear", t, duration_, w.stepCount() - startSteps_, w.grainCount());
    lastTime_ = t;
    cursor_ = c;
    if (checkpoint_ && Clock::now() - lastCheckpoint_ >= checkpointEvery_) {
      checkpoint_();
      lastCheckpoint_ = Clock::now();
    }
    if (t >= stopAt_ || w.stepCount() >= stopAtStep_) stopped_ = true;
    return gStopSignal == 0 && !stopped_;
  }
  double stopAt_ = std::numeric_limits<double>::infinity();
  std::uint64_t stopAtStep_ = std::numeric_limits<std::uint64_t>::max();
  bool stopped_ = false;            // reached --stop-at or --stop-at-step
  double checkpointSeconds_ = 0.0;  // wall time spent writing checkpoints
  std::size_t checkpointCount_ = 0;
  // Writes a checkpoint of the current state (set by runSimulate when there is a run file).
  std::function<void()> checkpoint_;
  std::chrono::duration<double> checkpointEvery_{600.0};
  Clock::time_point lastCheckpoint_ = Clock::now();
  sim::ShearCursor cursor_;
  double lastTime_ = 0.0;
  std::uint64_t startSteps_ = 0;
  double muSum_ = 0.0;
  std::size_t muCount_ = 0;
  sim::SeriesRecord last_;
  sim::VelocityProfile* profile_ = nullptr;  // sampled at each series record

 private:
  sim::RunFile* file_;
  Progress& progress_;
  double duration_;
};

void printProfile(const sim::World& world, double wall) {
  const sim::StepProfile& p = world.profile();
  double sum = 0.0;
  for (double s : p.seconds) sum += s;
  std::fprintf(stderr,
               "\nstep profile (%llu steps, %llu neighbour rebuilds, %.3g s in stages, "
               "%.3g s wall):\n",
               static_cast<unsigned long long>(p.steps),
               static_cast<unsigned long long>(p.neighbourRebuilds), sum, wall);
  std::fprintf(stderr, "  %-20s %10s %12s %7s\n", "stage", "seconds", "us/step", "share");
  for (int k = 0; k < static_cast<int>(sim::Stage::kCount); ++k) {
    const double s = p.seconds[static_cast<std::size_t>(k)];
    std::fprintf(
        stderr, "  %-20s %10.4f %12.3f %6.1f%%\n", sim::stageName(static_cast<sim::Stage>(k)), s,
        p.steps ? 1e6 * s / static_cast<double>(p.steps) : 0.0, sum > 0 ? 100.0 * s / sum : 0.0);
  }
}

}  // namespace

namespace {

struct ShearSetup {
  const sim::SceneDef& scene;
  const std::string& sceneText;
  sim::World& world;
  const std::string& out;  // the run file ("" : none)
  bool quiet, profile;
  double checkpointInterval;
  Clock::time_point start;
  double stopAt = std::numeric_limits<double>::infinity();
  std::uint64_t stopAtStep = std::numeric_limits<std::uint64_t>::max();
  std::string runId = "";                 // the run file's run_id ("": RunFile makes one)
  sim::CompactionCursor compaction = {};  // where the compaction ended (in shear checkpoints)
};

using sim::RunCounters;

// The file a run writes: RUN.nc, or for a resumed run the other of RUN.nc and RUN.nc.resume than
// the one holding its records (so that a stop during it leaves the checkpoint's records intact).
std::string targetOf(const std::string& out, bool resumed, const std::string& recordsFrom) {
  return resumed && std::filesystem::path(recordsFrom).filename() ==
                        std::filesystem::path(out).filename()
             ? out + ".resume"
             : out;
}

// Whether the file system holding `path` is full (a write failed with ENOSPC, which netCDF and
// HDF5 report only as a generic error).
bool diskFull(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
  const std::filesystem::space_info sp = std::filesystem::space(dir, ec);
  return errno == ENOSPC || (!ec && sp.available < (64u << 10));
}

int shearPhase(const ShearSetup& su, sim::CheckpointReader* resumed, Progress& progress,
               const std::string& recordsFrom, const RunCounters& before,
               const sim::ShearCursor& cursorIn);

// shearPhase, with a full disk named as such: the run file being written is removed (a file
// cut short by a failed write is not left under the run's name) and the message says why.
int shearOnDisk(const ShearSetup& su, sim::CheckpointReader* resumed, Progress& progress,
                const std::string& recordsFrom = "", const RunCounters& before = {},
                const sim::ShearCursor& cursorIn = {}) {
  try {
    errno = 0;
    return shearPhase(su, resumed, progress, recordsFrom, before, cursorIn);
  } catch (const std::exception& e) {
    if (su.out.empty() || !diskFull(su.out)) throw;
    const std::string target = targetOf(su.out, resumed != nullptr, recordsFrom);
    std::error_code ec;
    std::filesystem::remove(target, ec);
    throw InputError("--out " + su.out + ": no space left on device (" + target +
                     " removed; free some space, then run again" +
                     (std::filesystem::exists(su.out + ".checkpoint") ? " or --resume)" : ")"));
  }
}

// Shears (from the start, or from `resumed`), writing the run file and checkpoints; closes the
// file cleanly on a stop signal after a last checkpoint. `resumed` has been read up to the
// fluid's state; the fluid stage is built here.
int shearPhase(const ShearSetup& su, sim::CheckpointReader* resumed, Progress& progress,
               const std::string& recordsFrom, const RunCounters& before,
               const sim::ShearCursor& cursorIn) {
  sim::World& world = su.world;
  std::unique_ptr<sim::FluidCoupling> fluidStage = sim::makeFluidStage(su.scene, world);
  sim::FluidCoupling* fluid = fluidStage.get();
  if (resumed && fluid) fluid->load(*resumed);
  if (fluid && !su.quiet) std::fprintf(stderr, "%s\n", fluid->describe().c_str());
  world.setFluidCoupling(std::move(fluidStage));

  // A resumed run writes the other of RUN.nc and RUN.nc.resume than the one holding its
  // records, so that a stop during it leaves the checkpoint's records intact.
  const std::string resumePath = su.out + ".resume";
  const std::string target = targetOf(su.out, resumed != nullptr, recordsFrom);
  const std::string checkpointPath = su.out + ".checkpoint";
  // The velocity profile (wall slip, inertial number): bands from the wall height at the shear
  // start, so that a resumed run keeps the run's bands; its sums follow the fluid's blocks in a
  // checkpoint. Declared before the file, whose writers it feeds.
  sim::VelocityProfile profile(world, resumed ? cursorIn.h0 : world.diagnostics().wallHeight);
  if (resumed) profile.load(*resumed);
  std::unique_ptr<sim::RunFile> file;
  if (!su.out.empty()) file = std::make_unique<sim::RunFile>(target, world, su.sceneText, su.runId);
  if (file && fluid) fluid->addOutputs(*file, world);
  if (file) sim::addProfileOutputs(*file, profile, world);
  if (file && resumed) {
    io::copyRunData(recordsFrom, file->writer(), before.series, before.frames);
    file->setCounts(before.series, before.frames);
    file->writer().sync();
  }
  Observer obs(file.get(), progress, su.scene.shear.duration);
  obs.profile_ = &profile;
  const auto profileSummary = [&]() {
    return sim::summarise(sim::meanOf(profile.run()), su.scene.shear.velocity);
  };
  obs.startSteps_ = resumed ? before.startSteps : world.stepCount();
  obs.muSum_ = before.muSum;
  obs.muCount_ = before.muCount;
  obs.lastTime_ = before.lastTime;
  obs.cursor_ = cursorIn;
  obs.stopAt_ = su.stopAt;
  obs.stopAtStep_ = su.stopAtStep;
  auto counters = [&]() {
    RunCounters n;
    n.series = file->seriesCount();
    n.frames = file->frameCount();
    n.startSteps = obs.startSteps_;
    n.muCount = obs.muCount_;
    n.muSum = obs.muSum_;
    n.lastTime = obs.lastTime_;
    return n;
  };
  if (file) {
    obs.checkpointEvery_ = std::chrono::duration<double>(su.checkpointInterval);
    obs.checkpoint_ = [&]() {
      const Clock::time_point t0 = Clock::now();
      file->writer().sync();
      sim::RunCheckpoint ck;
      ck.scene = su.sceneText;
      ck.runId = file->runId();
      ck.recordsIn = target;
      ck.phase = sim::RunPhase::kShear;
      ck.compaction = su.compaction;
      ck.counters = counters();
      ck.cursor = obs.cursor_;
      sim::saveRunCheckpoint(checkpointPath, ck, world, fluid, &profile);
      obs.checkpointSeconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
      ++obs.checkpointCount_;
    };
  }
  progress.reset(0);
  const Clock::time_point shearStart = Clock::now();
  const std::uint64_t steps = sim::shear(world, obs, resumed ? &cursorIn : nullptr);
  const double shearWall = std::chrono::duration<double>(Clock::now() - shearStart).count();
  progress.done();
  if (obs.stopped_ && file) {
    obs.checkpoint_();
    file->close();
    if (!su.quiet)
      std::fprintf(stderr,
                   "simulate: stopped at shear time %.6g s (%s); continue with: liqcrit simulate "
                   "--resume %s\n",
                   obs.lastTime_, obs.lastTime_ >= su.stopAt ? "--stop-at" : "--stop-at-step",
                   su.out.c_str());
    return 0;
  }
  if (file)
    sim::writeProfileAttributes(file->writer(), profileSummary(), world, profile.run().samples);
  if (gStopSignal && file) {
    obs.checkpoint_();
    file->writer().setAttribute("stopped_early", std::string(signalName(gStopSignal)) +
                                                     " at shear time " +
                                                     std::to_string(obs.lastTime_) + " s");
  }
  if (file) file->close();
  if (gStopSignal) {
    std::fprintf(stderr, "simulate: stopped by %s at shear time %.6g s%s\n",
                 signalName(gStopSignal), obs.lastTime_,
                 file ? (std::string("; ") + target + " closed with every record so far; " +
                         "continue with: liqcrit simulate --resume " + su.out)
                            .c_str()
                      : "");
    return 128 + gStopSignal;
  }
  if (file) {
    std::error_code ec;
    if (target != su.out) std::filesystem::rename(target, su.out, ec);
    if (ec) throw InputError("--out " + su.out + ": cannot replace (" + ec.message() + ")");
    std::filesystem::remove(resumePath, ec);
    std::filesystem::remove(checkpointPath, ec);
    std::filesystem::remove(su.out + ".lock", ec);
  }
  const double wall = std::chrono::duration<double>(Clock::now() - su.start).count();
  if (!su.quiet) {
    std::fprintf(stderr,
                 "shear: %llu steps of %.4g s in %.3g s (%.3g particle-steps/s); mean mu_a over "
                 "the second half %.4f; final porosity %.4f\n",
                 static_cast<unsigned long long>(steps), world.timeStep(), shearWall,
                 shearWall > 0 ? static_cast<double>(steps * world.grainCount()) / shearWall : 0.0,
                 obs.muCount_ ? obs.muSum_ / static_cast<double>(obs.muCount_) : 0.0,
                 obs.last_.porosity);
    const sim::ProfileSummary ps = profileSummary();
    const sim::SceneDef& sc = su.scene;
    const auto inertial = [&](double rate) {
      return sim::inertialNumber(rate, sc.grains.diameter_mean, sc.grains.density,
                                 sc.shear.normal_stress);
    };
    std::fprintf(stderr,
                 "inertial number over the second half: bulk %.3g, near the bottom wall %.3g, "
                 "near the top wall %.3g, nominal (V/H) %.3g; wall slip (first free row / no "
                 "slip) bottom %.3g, top %.3g; slip length (bulk line, mean diameters) "
                 "bottom %.3g, top %.3g\n",
                 inertial(ps.shearRateBulk), inertial(ps.shearRateBottom),
                 inertial(ps.shearRateTop), inertial(ps.shearRateNominal), ps.slipBottom,
                 ps.slipTop, ps.slipLengthBottom / sc.grains.diameter_mean,
                 ps.slipLengthTop / sc.grains.diameter_mean);
    if (file) std::fprintf(stderr, "wrote %s\n", su.out.c_str());
  }
  if (su.profile) {
    printProfile(world, wall);
    if (fluid)
      std::fprintf(stderr, "  fluid pressure solves short of their tolerance: %d\n",
                   fluid->nonConvergedSolves());
    if (obs.checkpointCount_)
      std::fprintf(stderr, "  checkpoints: %zu in %.4g s (%.3g ms each, %.3g%% of the shear)\n",
                   obs.checkpointCount_, obs.checkpointSeconds_,
                   1e3 * obs.checkpointSeconds_ / static_cast<double>(obs.checkpointCount_),
                   shearWall > 0 ? 100.0 * obs.checkpointSeconds_ / shearWall : 0.0);
  }
  return 0;
}

// The compaction's observer: the progress display, checkpoints at the run's interval (when
// there is a run file), and a stop on a signal or --stop-at-step.
class CompactionWatch : public sim::CompactionObserver {
 public:
  CompactionWatch(Progress& progress, double maxTime) : progress_(progress), maxTime_(maxTime) {}
  bool progress(const sim::World& w, const sim::CompactionCursor& c) override {
    progress_.update("compaction", w.time(), maxTime_, w.stepCount(), w.grainCount());
    cursor_ = c;
    if (checkpoint_ && Clock::now() - lastCheckpoint_ >= checkpointEvery_) {
      checkpoint_();
      lastCheckpoint_ = Clock::now();
    }
    if (w.stepCount() >= stopAtStep_) stopped_ = true;
    return gStopSignal == 0 && !stopped_;
  }
  std::uint64_t stopAtStep_ = std::numeric_limits<std::uint64_t>::max();
  bool stopped_ = false;  // reached --stop-at-step
  std::function<void()> checkpoint_;
  std::chrono::duration<double> checkpointEvery_{600.0};
  Clock::time_point lastCheckpoint_ = Clock::now();
  sim::CompactionCursor cursor_;
  double checkpointSeconds_ = 0.0;
  std::size_t checkpointCount_ = 0;

 private:
  Progress& progress_;
  double maxTime_;
};

// Compacts the loose packing, or continues the compaction at `resume`, with checkpoints of the
// compaction beside the run file (RUN.nc.checkpoint, no records yet) at the run's interval and
// on a stop. Then writes output.packing. Returns the exit code when the run stopped during the
// compaction (a signal, --stop-at-step), nothing when the compaction ended.
std::optional<int> compactionPhase(ShearSetup& su, Progress& progress,
                                   const sim::CompactionCursor* resume) {
  sim::World& world = su.world;
  const sim::SceneDef& scene = su.scene;
  const std::string checkpointPath = su.out + ".checkpoint";
  CompactionWatch watch(progress, scene.shear.compaction_max_time);
  watch.stopAtStep_ = su.stopAtStep;
  if (resume) watch.cursor_ = *resume;
  if (!su.out.empty()) {
    watch.checkpointEvery_ = std::chrono::duration<double>(su.checkpointInterval);
    watch.checkpoint_ = [&]() {
      const Clock::time_point t0 = Clock::now();
      sim::RunCheckpoint ck;
      ck.scene = su.sceneText;
      ck.runId = su.runId;
      ck.phase = sim::RunPhase::kCompaction;
      ck.compaction = watch.cursor_;
      sim::saveRunCheckpoint(checkpointPath, ck, world, nullptr);
      watch.checkpointSeconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
      ++watch.checkpointCount_;
    };
  }
  progress.reset(world.stepCount());
  const sim::CompactionResult c = sim::compact(world, watch, resume);
  progress.done();
  if (su.profile && watch.checkpointCount_)
    std::fprintf(stderr, "compaction checkpoints: %zu in %.4g s (%.3g ms each)\n",
                 watch.checkpointCount_, watch.checkpointSeconds_,
                 1e3 * watch.checkpointSeconds_ / static_cast<double>(watch.checkpointCount_));
  if (c.stopped) {
    const std::string why =
        gStopSignal ? std::string("by ") + signalName(gStopSignal)
                    : "at step " + std::to_string(world.stepCount()) + " (--stop-at-step)";
    if (su.out.empty()) {
      std::fprintf(stderr, "simulate: stopped %s during the preparation; no run file written\n",
                   why.c_str());
    } else {
      watch.checkpoint_();
      if (!su.quiet || gStopSignal)
        std::fprintf(stderr,
                     "simulate: stopped %s during the compaction at time %.6g s; no run file yet; "
                     "continue with: liqcrit simulate --resume %s\n",
                     why.c_str(), c.time, su.out.c_str());
    }
    return gStopSignal ? 128 + gStopSignal : 0;
  }
  su.compaction = c.cursor;
  if (!su.quiet || !c.settled)
    std::fprintf(stderr, "compaction: %s after %.4g s (%llu steps), porosity %.4f, height %.4g m\n",
                 c.settled ? "settled" : "WARNING: not settled", c.time,
                 static_cast<unsigned long long>(c.steps), c.porosity, c.wallHeight);
  if (!scene.output.packing.empty()) {
    std::ofstream os(scene.output.packing, std::ios::binary);
    os << sim::formatPacking(world.packing());
    if (!os) throw InputError("output.packing " + scene.output.packing + ": cannot write");
  }
  return std::nullopt;
}

void installStopSignals() {
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  std::signal(SIGHUP, onStopSignal);  // a closed terminal or ssh session: as SIGTERM
}

int resumeSimulate(const std::string& run, int threads, double checkpointInterval, bool quiet,
                   bool profile, double stopAt, std::uint64_t stopAtStep) {
  const std::string checkpointPath = run + ".checkpoint";
  if (!std::filesystem::exists(checkpointPath))
    throw InputError("--resume " + run + ": no checkpoint " + checkpointPath +
                     " (the run finished, or was started without --out)");
  sim::lockForThisProcess(run + ".lock", "--resume " + run);  // one process per run
  sim::CheckpointReader in(checkpointPath);
  const sim::RunCheckpoint ck = sim::readRunCheckpoint(in);
  sim::checkCheckpointBelongs(run, checkpointPath, ck);
  const std::string recordsIn = sim::checkpointRecordsPath(checkpointPath, ck);
  const sim::SceneDef scene = sim::loadScene(ck.scene, {}, checkpointPath);
  sim::WorldOptions wo;
  wo.threads = threads;
  wo.profile = profile;
  sim::World world(scene, sim::generateLoosePacking(scene), wo);
  world.loadState(in);
  const bool compacting = ck.phase == sim::RunPhase::kCompaction;
  if (!compacting && ck.hasFluid != (scene.fluid.model != sim::FluidModel::kNone))
    throw InputError("checkpoint " + checkpointPath + ": fluid state does not match the scene");
  Progress progress(quiet);
  installStopSignals();
  ShearSetup setup{scene,    ck.scene,           world,        run,    quiet,
                   profile,  checkpointInterval, Clock::now(), stopAt, stopAtStep,
                   ck.runId, ck.compaction};
  // Said even with -q (which silences the progress display): a run's log, a study variant's
  // for one, then tells that it continued from a checkpoint.
  if (compacting) {
    std::fprintf(stderr, "resuming %s in the compaction at time %.6g s (window %llu)\n",
                 run.c_str(), world.time() - ck.compaction.startTime,
                 static_cast<unsigned long long>(ck.compaction.window));
    if (const std::optional<int> stopped = compactionPhase(setup, progress, &ck.compaction))
      return *stopped;
    return shearOnDisk(setup, nullptr, progress);
  }
  std::fprintf(stderr, "resuming %s at shear time %.6g s (%llu series records)\n", run.c_str(),
               ck.counters.lastTime, static_cast<unsigned long long>(ck.counters.series));
  return shearOnDisk(setup, &in, progress, recordsIn, ck.counters, ck.cursor);
}

}  // namespace

namespace {

// An existing file is replaced only when asked (--overwrite): a rerun into the same name must
// not silently destroy a finished run or a prepared packing.
void refuseExisting(const std::string& option, const std::string& path, bool overwrite) {
  std::error_code ec;
  if (path.empty() || path == "-" || overwrite || !std::filesystem::is_regular_file(path, ec))
    return;
  throw InputError(option + " " + shortened(path) + ": exists (--overwrite replaces it)");
}

// A path that a scene file (not the command line) names for writing stays inside the scene
// file's folder, which it is relative to: no absolute path, no "..".
void confineFilePath(const std::string& key, const std::string& path, const std::string& file) {
  const std::filesystem::path p(path);
  bool escapes = p.is_absolute() || p.has_root_name() || p.has_root_directory();
  for (const auto& part : p) escapes = escapes || part == "..";
  if (escapes)
    throw InputError(file + ": " + key + " = " + shortened(path) +
                     ": a path in a file must be relative and without '..' (give it on the "
                     "command line to write elsewhere)");
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// Whether `key` (grains.packing, output.packing) was given on the command line (--set, and
// --packing / --save-packing, which become --set overrides) rather than by the scene file.
bool onCommandLine(const std::vector<std::string>& sets, const std::string& key) {
  return std::any_of(sets.begin(), sets.end(), [&](const std::string& s) {
    const auto eq = s.find('=');
    return eq != std::string::npos && trimmed(s.substr(0, eq)) == key;
  });
}

// A relative path that the scene file names is relative to the scene file's folder (as a
// study's scene path is to the study file's), not to the folder the command runs in; one given
// on the command line stays relative to the current folder. The scene text that the run file
// and its checkpoint keep holds the resolved paths.
void resolveFromSceneFolder(sim::SceneDef& scene, const std::string& scenePath,
                            const std::vector<std::string>& sets) {
  const std::filesystem::path folder = std::filesystem::path(scenePath).parent_path();
  const std::pair<const char*, std::string*> paths[] = {{"grains.packing", &scene.grains.packing},
                                                        {"output.packing", &scene.output.packing}};
  for (const auto& [key, path] : paths) {
    if (path->empty() || onCommandLine(sets, key) || std::filesystem::path(*path).is_absolute())
      continue;
    *path = (folder / *path).lexically_normal().string();
  }
}

// The run's outputs, checked before any work (a run must not fail at its end because it cannot
// write): not an input, writable, not an existing file unless --overwrite; the run file locked
// for this process.
void checkOutputs(const sim::SceneDef& scene, const std::string& scenePath, const std::string& out,
                  const std::string& savePacking, bool overwrite) {
  io::refuseOverwritingInput("--out", out, scenePath);
  if (!scene.grains.packing.empty()) io::refuseOverwritingInput("--out", out, scene.grains.packing);
  // Output paths before any work: a run must not fail at its end because it cannot write.
  if (!out.empty()) io::checkOutputPath("--out", out);
  if (!scene.output.packing.empty()) io::checkOutputPath("output.packing", scene.output.packing);
  refuseExisting("--out", out, overwrite);
  refuseExisting(savePacking.empty() ? "output.packing" : "--save-packing", scene.output.packing,
                 overwrite);
  if (!out.empty() && out.rfind("/dev/", 0) != 0)
    sim::lockForThisProcess(out + ".lock", "--out " + out);  // last: no lock file for a refused run
}

}  // namespace

int runSimulate(int argc, char** argv) {
  po::options_description opts(
      "usage: liqcrit simulate SCENE.ini [--set section.key=value ...] [--out RUN.nc]\n\n"
      "Runs the reference 2D grain simulator: prepares a packing (or loads one), compacts it\n"
      "under shear.normal_stress, shears it for shear.duration and writes a CF netCDF-4 run\n"
      "file (time series over `time`, grain snapshots over `frame`). Options");
  std::vector<std::string> sets;
  std::string out, packing, savePacking, scenePath, resume;
  int threads = 1;
  long long stopAtStepValue = -1;
  Seconds checkpointEvery{600.0}, stopAtTime{std::numeric_limits<double>::infinity()};
  opts.add_options()("help,h", "this help, then every scene key with its default")(
      "set", po::value(&sets)->composing(), "override a scene key: section.key=value (repeatable)")(
      "out,o", po::value(&out), "run file to write (netCDF-4); default: none, summary only")(
      "packing", po::value(&packing), "start from this prepared packing (= grains.packing)")(
      "save-packing", po::value(&savePacking), "save the prepared packing (= output.packing)")(
      "threads,j", po::value(&threads)->default_value(1),
      "threads (results do not depend on the count)")(
      "profile", "print the time spent in each stage of the step")(
      "checkpoint-interval", po::value(&checkpointEvery)->default_value(Seconds{600.0}, "600 s"),
      "wall time between checkpoints (seconds, or with a unit: '10 min'; RUN.nc.checkpoint; also "
      "written on SIGINT/SIGTERM)")(
      "resume", po::value(&resume),
      "continue the stopped run RUN.nc from its checkpoint (the scene comes from it)")(
      "stop-at", po::value(&stopAtTime),
      "stop at this shear time (seconds, or with a unit: '20 ms') as on SIGTERM: last checkpoint, "
      "run file closed (exit 0)")(
      "stop-at-step", po::value(&stopAtStepValue),
      "stop at this step of the run (compaction and shear counted together; checked every 256 "
      "steps) as on SIGTERM: last checkpoint (exit 0)")(
      "overwrite", "replace an existing --out or --save-packing (output.packing) file")(
      "quiet,q", "no progress display");
  const po::variables_map vm = parseCommandLine(argc, argv, opts, "scene", scenePath, "simulate");
  const double checkpointInterval = checkpointEvery.value, stopAt = stopAtTime.value;
  if (vm.count("stop-at-step") && stopAtStepValue <= 0)
    throw InputError("--stop-at-step " + std::to_string(stopAtStepValue) + ": must be > 0");
  const std::uint64_t stopAtStep = stopAtStepValue > 0 ? static_cast<std::uint64_t>(stopAtStepValue)
                                                       : std::numeric_limits<std::uint64_t>::max();
  if (vm.count("help")) {
    std::cout << opts << "\nScene keys and defaults (INI sections; --set section.key=value):\n"
              << sim::formatScene(sim::SceneDef{});
    return 0;
  }
  {
    // More threads than cores only slows the run; far more exhausts the machine.
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    if (threads < 1 || static_cast<unsigned>(threads) > cores)
      throw InputError("--threads " + std::to_string(threads) + ": expected 1 to " +
                       std::to_string(cores) + " (the cores of this machine)");
  }
  if (!(checkpointInterval > 0.0))
    throw InputError("--checkpoint-interval " + std::to_string(checkpointInterval) +
                     ": must be > 0 seconds");
  if (!resume.empty()) {
    if (!scenePath.empty() || !sets.empty() || !out.empty() || !packing.empty() ||
        !savePacking.empty())
      throw InputError("--resume " + resume +
                       ": takes no scene, --set, --out or packing (they come from the checkpoint)");
    return resumeSimulate(resume, threads, checkpointInterval, vm.count("quiet") > 0,
                          vm.count("profile") > 0, stopAt, stopAtStep);
  }
  if (scenePath.empty()) throw InputError("simulate: no scene file given (see --help)");
  if (!(stopAt > 0.0)) throw InputError("--stop-at: must be > 0 seconds of shear");
  if (stopAt < std::numeric_limits<double>::infinity() && out.empty())
    throw InputError("--stop-at: needs --out (the checkpoint goes beside the run file)");
  if (vm.count("stop-at-step") && out.empty())
    throw InputError("--stop-at-step: needs --out (the checkpoint goes beside the run file)");

  if (!packing.empty()) sets.push_back("grains.packing=" + packing);
  if (!savePacking.empty()) sets.push_back("output.packing=" + savePacking);
  sim::SceneDef scene = sim::loadScene(io::readTextFile(scenePath, "scene"), sets, scenePath);
  // A packing path the scene file names for writing stays inside the scene's folder.
  if (!scene.output.packing.empty() && !onCommandLine(sets, "output.packing"))
    confineFilePath("output.packing", scene.output.packing, "scene " + scenePath);
  resolveFromSceneFolder(scene, scenePath, sets);
  checkOutputs(scene, scenePath, out, savePacking, vm.count("overwrite") > 0);
  const std::string sceneText = sim::formatScene(scene);
  const bool quiet = vm.count("quiet") > 0;
  sim::WorldOptions wo;
  wo.threads = threads;
  wo.profile = vm.count("profile") > 0;
  Progress progress(quiet);
  installStopSignals();
  const Clock::time_point start = Clock::now();

  std::unique_ptr<sim::World> world;
  if (!scene.grains.packing.empty()) {
    const sim::Packing p =
        sim::parsePacking(io::readTextFile(scene.grains.packing, "packing"), scene.grains.packing);
    std::size_t nFree = 0;
    for (const sim::PackedGrain& g : p.grains) nFree += g.kind == sim::GrainKind::kFree;
    const std::size_t want = static_cast<std::size_t>(scene.grains.columns) *
                             static_cast<std::size_t>(scene.grains.rows);
    if (nFree != want)
      throw InputError(
          "packing " + scene.grains.packing + ": " + std::to_string(nFree) +
          " free grains, the scene has grains.columns * grains.rows = " + std::to_string(want));
    world = std::make_unique<sim::World>(scene, p, wo);
    if (!quiet)
      std::fprintf(stderr, "packing %s: %zu grains\n", scene.grains.packing.c_str(),
                   p.grains.size());
  } else {
    world = std::make_unique<sim::World>(scene, sim::generateLoosePacking(scene), wo);
  }
  // The run's id from the start: a checkpoint of the compaction carries it before the run file
  // exists, and the run file gets it when the shear starts.
  const std::string runId = out.empty() ? std::string() : sim::makeRunId(out, sceneText);
  ShearSetup setup{scene, sceneText, *world,     out,  quiet, wo.profile, checkpointInterval,
                   start, stopAt,    stopAtStep, runId};
  if (scene.grains.packing.empty())
    if (const std::optional<int> stopped = compactionPhase(setup, progress, nullptr))
      return *stopped;
  return shearOnDisk(setup, nullptr, progress);
}

}  // namespace liqcrit::app
