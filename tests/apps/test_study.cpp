// Checkpoints, resume and studies, end to end: a stopped and resumed run equals the uninterrupted
// one bit for bit (dry and with the grid fluid, stopped in the shear or in the compaction; a
// study stopped in a variant's compaction); a study with a failing variant completes the
// others; the same study on a local pool and under mpirun -n 2 gives identical runs, and only a
// study under MPI loads the MPI plugin; every bad
// study key gives one line; the index opens in xarray.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "run_command.hpp"

namespace liqcrit::test {
namespace {

const std::string kExe = LIQCRIT_EXE;

// A small, fast layer (20 x 6 grains), drained, with frames.
void writeSmallScene(const std::filesystem::path& dir) {
  std::ofstream(dir / "small.ini") << "seed = 3\n"
                                      "[grains]\ncolumns = 20\nrows = 6\n"
                                      "[shear]\nduration = 4e-3\ncompaction_window = 5e-4\n"
                                      "compaction_max_time = 0.01\ncompaction_speed = 3\n"
                                      "[fluid]\nmodel = grid\nboundary = drained\n"
                                      "permeability = 1e-14\n"
                                      "[output]\nseries_interval = 1e-4\nframe_interval = 1e-3\n";
}

// The data of every variable, at full precision (ncdump without its first line, the file name,
// and without run_id, which tells runs apart by design).
std::string dataOf(const std::filesystem::path& dir, const std::string& file) {
  const CommandResult r =
      runShell("(ncdump -p 9,17 " + file + " | tail -n +2 | grep -v ':run_id = ')", dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_GT(r.out.size(), 1000u) << file << ": " << r.err;
  return r.out;
}

TEST(Checkpoint, StoppedAndResumedRunEqualsTheUninterruptedOne) {
  const auto dir = scratchDir("checkpoint-resume");
  writeSmallScene(dir);
  for (const char* fluid : {"grid", "none"}) {
    const std::string set = std::string(" --set fluid.model=") + fluid;
    ASSERT_EQ(
        runShell(kExe + " simulate small.ini -q" + set + " -o a.nc --overwrite", dir).exitCode, 0);
    // Stopped twice (the second stop during a resumed run), then resumed to the end; the run's
    // folder is moved after the first stop, and the last resume runs from inside it.
    std::filesystem::remove_all(dir / "run");
    std::filesystem::remove_all(dir / "moved");
    std::filesystem::create_directory(dir / "run");
    CommandResult r =
        runShell(kExe + " simulate small.ini -q" + set + " -o run/b.nc --stop-at 1e-3", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ASSERT_TRUE(std::filesystem::exists(dir / "run/b.nc.checkpoint"));
    std::filesystem::rename(dir / "run", dir / "moved");
    r = runShell(kExe + " simulate --resume moved/b.nc -q --stop-at 2.5e-3", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = runShell(kExe + " simulate --resume b.nc -q", dir / "moved");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "moved/b.nc.checkpoint"));
    EXPECT_FALSE(std::filesystem::exists(dir / "moved/b.nc.resume"));
    const std::string a = dataOf(dir, "a.nc"), b = dataOf(dir / "moved", "b.nc");
    EXPECT_GT(a.size(), 1000u);
    EXPECT_TRUE(a == b) << fluid << ": the resumed run differs";
    // Not vacuous: a run of another seed differs.
    ASSERT_EQ(
        runShell(kExe + " simulate small.ini -q --set seed=4" + set + " -o c.nc --overwrite", dir)
            .exitCode,
        0);
    EXPECT_NE(a, dataOf(dir, "c.nc"));
  }
}

// The same, stopped during the compaction (--stop-at-step counts the compaction's steps and
// the shear's together; this scene compacts in 15477 steps): twice in the compaction, before
// any run file exists, once in the shear, then to the end. A compaction checkpoint left beside
// the finished run (a kill after the shear started, before its first checkpoint) resumes it
// again to the same file; beside another run's file it is refused.
TEST(Checkpoint, StoppedDuringTheCompactionAndResumedEqualsTheUninterruptedOne) {
  const auto dir = scratchDir("checkpoint-compaction");
  writeSmallScene(dir);
  for (const char* fluid : {"grid", "none"}) {
    const std::string set = std::string(" --set fluid.model=") + fluid;
    ASSERT_EQ(
        runShell(kExe + " simulate small.ini -q" + set + " -o a.nc --overwrite", dir).exitCode, 0);
    std::filesystem::remove_all(dir / "run");
    std::filesystem::create_directory(dir / "run");
    CommandResult r = runShell(kExe + " simulate small.ini" + set +
                                   " -o run/b.nc --stop-at-step 5000 --checkpoint-interval 1e-9",
                               dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("stopped at step 5120 (--stop-at-step) during the compaction"),
              std::string::npos)
        << r.err;
    ASSERT_TRUE(std::filesystem::exists(dir / "run/b.nc.checkpoint"));
    EXPECT_FALSE(std::filesystem::exists(dir / "run/b.nc"));  // no run file before the shear
    std::filesystem::copy_file(dir / "run/b.nc.checkpoint", dir / "compaction.checkpoint",
                               std::filesystem::copy_options::overwrite_existing);
    r = runShell(kExe + " simulate --resume run/b.nc --stop-at-step 10000", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("resuming run/b.nc in the compaction at time"), std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "run/b.nc"));
    r = runShell(kExe + " simulate --resume run/b.nc -q --stop-at-step 20000", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "run/b.nc"));  // stopped in the shear
    r = runShell(kExe + " simulate --resume run/b.nc -q", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "run/b.nc.checkpoint"));
    const std::string a = dataOf(dir, "a.nc");
    EXPECT_TRUE(a == dataOf(dir / "run", "b.nc")) << fluid << ": the resumed run differs";
    // A compaction checkpoint beside its own finished run: resumed again, to the same data.
    std::filesystem::copy_file(dir / "compaction.checkpoint", dir / "run/b.nc.checkpoint");
    r = runShell(kExe + " simulate --resume run/b.nc -q", dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(a == dataOf(dir / "run", "b.nc")) << fluid << ": resumed again, the run differs";
    // Beside another run of the same name: refused, and that run is left as it was.
    std::filesystem::copy_file(dir / "a.nc", dir / "run/c.nc",
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::copy_file(dir / "compaction.checkpoint", dir / "run/c.nc.checkpoint",
                               std::filesystem::copy_options::overwrite_existing);
    expectOneLineError(runShell(kExe + " simulate --resume run/c.nc", dir),
                       "checkpoint run/c.nc.checkpoint belongs to another run: its run_id");
  }
}

// With the contact surface searched between records (criterion.contact_interval), its low since
// the last record is in the checkpoint: a run stopped in the shear and resumed equals the
// uninterrupted one. The stop (shear step 2048; records every 442 steps) falls where the low of
// the next record lies before the stop, so a checkpoint without it would change that record.
TEST(Checkpoint, ContactSurfaceLowSurvivesAResume) {
  const auto dir = scratchDir("checkpoint-contact-low");
  writeSmallScene(dir);
  const std::string set = " --set criterion.contact_interval=1";
  ASSERT_EQ(runShell(kExe + " simulate small.ini -q" + set + " -o a.nc", dir).exitCode, 0);
  std::filesystem::create_directory(dir / "run");
  CommandResult r = runShell(kExe + " simulate small.ini -q" + set +
                                 " -o run/b.nc --stop-at-step 17400 --checkpoint-interval 1e-9",
                             dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(dir / "run/b.nc"));  // stopped in the shear
  r = runShell(kExe + " simulate --resume run/b.nc -q", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string a = dataOf(dir, "a.nc");
  EXPECT_NE(a.find("contact_weakest_normal_low"), std::string::npos);
  EXPECT_TRUE(a == dataOf(dir / "run", "b.nc")) << "the resumed run differs";
}

// A shear checkpoint in the format before the compaction had checkpoints (version 2: no
// run_phase or compaction block; rewritten here from a version-3 one) still resumes, bit for bit.
TEST(Checkpoint, AVersion2CheckpointStillResumes) {
  const auto dir = scratchDir("checkpoint-v2");
  writeSmallScene(dir);
  ASSERT_EQ(runShell(kExe + " simulate small.ini -q -o a.nc", dir).exitCode, 0);
  ASSERT_EQ(runShell(kExe + " simulate small.ini -q -o b.nc --stop-at 1e-3", dir).exitCode, 0);
  std::ofstream(dir / "v2.py")
      << "import struct\n"
         "b = open('b.nc.checkpoint', 'rb').read()\n"
         "assert b.startswith(b'liqcrit-checkpoint 3\\n')\n"
         "out = bytearray(b'liqcrit-checkpoint 2\\n'); at = len(out)\n"
         "while at < len(b) - 32:\n"
         "    n = struct.unpack_from('<I', b, at)[0]; key = b[at + 4:at + 4 + n]\n"
         "    size, count = struct.unpack_from('<IQ', b, at + 4 + n)\n"
         "    end = at + 4 + n + 12 + size * count\n"
         "    if key not in (b'run_phase', b'compaction'): out += b[at:end]\n"
         "    at = end\n"
         "h = 1469598103934665603\n"
         "for c in out: h = ((h ^ c) * 1099511628211) % (1 << 64)\n"
         "out += struct.pack('<I', 8) + b'checksum' + struct.pack('<IQQ', 8, 1, h)\n"
         "open('b.nc.checkpoint', 'wb').write(out)\n";
  ASSERT_EQ(runShell("/usr/bin/python3 v2.py", dir).exitCode, 0);
  ASSERT_EQ(slurp(dir / "b.nc.checkpoint").rfind("liqcrit-checkpoint 2\n", 0), 0u);
  const CommandResult r = runShell(kExe + " simulate --resume b.nc", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("resuming b.nc at shear time"), std::string::npos) << r.err;
  EXPECT_TRUE(dataOf(dir, "a.nc") == dataOf(dir, "b.nc"));
}

TEST(Checkpoint, BadResumeGivesOneLine) {
  const auto dir = scratchDir("checkpoint-bad");
  expectOneLineError(runShell(kExe + " simulate --resume none.nc", dir), "no checkpoint");
  std::ofstream(dir / "x.nc.checkpoint") << "garbage";
  std::ofstream(dir / "x.nc") << "x";
  expectOneLineError(runShell(kExe + " simulate --resume x.nc", dir), "not a liqcrit checkpoint");
  writeSmallScene(dir);
  expectOneLineError(runShell(kExe + " simulate small.ini --resume x.nc", dir), "--resume");
  expectOneLineError(runShell(kExe + " simulate small.ini --stop-at 1e-3", dir), "--stop-at");
}

void writeStudy(const std::filesystem::path& dir, const std::string& name,
                const std::string& body) {
  std::ofstream(dir / name) << body;
}

TEST(Study, BadStudyKeysGiveOneClearLine) {
  const auto dir = scratchDir("study-bad");
  writeSmallScene(dir);
  const struct {
    const char* body;
    const char* needle;
  } cases[] = {
      {"[vary]\nseed = 1:2\n", "[study] scene: missing"},
      {"[study]\nscene = nope.ini\n", "no such file"},
      {"[study]\nscene = small.ini\nbogus = 1\n", "[study] bogus"},
      {"[study]\nscene = small.ini\n[vary]\ngrains.colour = 1, 2\n",
       "grains.colour: not a scene key"},
      {"[study]\nscene = small.ini\n[vary]\nseed = 5:1\n", "seed = 5:1"},
      {"[study]\nscene = small.ini\n[vary]\nseed = 1,,2\n", "empty value"},
      {"[study]\nscene = small.ini\ncombine = zip\n[vary]\nseed = 1:3\ncontact.friction = 0.3, "
       "0.4\n",
       "combine = zip"},
      {"[study]\nscene = small.ini\ncombine = mix\n", "combine = mix"},
      {"[study]\nscene = small.ini\n[vary]\ncontact.friction = 0.3, -1\n",
       "1 of 2 variants are invalid: variant 1 (contact.friction=-1)"},
      {"[study]\nscene = small.ini\n[set]\nseed = 2\n[vary]\nseed = 1:2\n",
       "both in [set] and in [vary]"},
      {"[bogus]\nx = 1\n", "unknown section"},
  };
  for (const auto& c : cases) {
    writeStudy(dir, "s.ini", c.body);
    expectOneLineError(runShell(kExe + " study s.ini --dry-run", dir), c.needle);
  }
}

TEST(Study, FailingVariantIsRecordedAndTheOthersComplete) {
  const auto dir = scratchDir("study-failing");
  writeSmallScene(dir);
  // Variant 1 cannot write its packing (a missing folder): it fails at its start, the others run.
  writeStudy(dir, "s.ini",
             "[study]\nscene = small.ini\ncombine = zip\n[vary]\nseed = 1:3\n"
             "output.packing = p1.pack, missing/p2.pack, p3.pack\n[set]\nshear.duration = 1e-3\n");
  const CommandResult dry = runShell(kExe + " study s.ini --dry-run", dir);
  ASSERT_EQ(dry.exitCode, 0) << dry.err;
  EXPECT_NE(dry.out.find("3 variants"), std::string::npos) << dry.out;
  const CommandResult r = runShell(kExe + " study s.ini --jobs 2 -q", dir);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("2 done, 1 failed, 0 pending"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "s" / "variant_0000.nc"));
  EXPECT_TRUE(std::filesystem::exists(dir / "s" / "variant_0002.nc"));
  const std::string result = slurp(dir / "s" / "variant_0001.result");
  EXPECT_NE(result.find("status failed"), std::string::npos) << result;
  EXPECT_NE(result.find("output.packing"), std::string::npos) << result;
  // A second start without --resume is refused; with it, nothing is left to run.
  expectOneLineError(runShell(kExe + " study s.ini", dir), "already holds a study");
  const CommandResult again = runShell(kExe + " study s.ini --resume", dir);
  EXPECT_EQ(again.exitCode, 0) << again.err;
  EXPECT_NE(again.err.find("0 to run"), std::string::npos) << again.err;
  if (havePython("xarray, netCDF4")) {
    const CommandResult py = runShell(
        "/usr/bin/python3 -c \"import xarray as xr; d = xr.open_dataset('s/study.nc'); "
        "print(list(d['status'].values), list(d['seed'].values), d['error'].values[1])\"",
        dir);
    EXPECT_EQ(py.exitCode, 0) << py.err;
    EXPECT_NE(py.out.find("[1, 2, 1] [1.0, 2.0, 3.0]"), std::string::npos) << py.out;
    EXPECT_NE(py.out.find("output.packing"), std::string::npos) << py.out;
  }
}

// A signal to the study alone (not to its process group, as `kill PID` sends it) reaches the
// running variant at once: it writes a checkpoint and stops, and so does the study.
TEST(Study, SignalToTheStudyStopsItsRunningVariant) {
  const auto dir = scratchDir("study-signal");
  writeSmallScene(dir);
  // One variant that would run for minutes.
  writeStudy(dir, "s.ini",
             "[study]\nscene = small.ini\n[vary]\nseed = 1\n[set]\n"
             "shear.duration = 10\n");
  const CommandResult r = runShell(
      "(" + kExe +
          " study s.ini & pid=$!; "
          "for i in $(seq 300); do [ -e s/variant_0000.log ] && break; sleep 0.1; done; "
          "sleep 1; kill -TERM $pid; "
          "for i in $(seq 300); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done; "
          "if kill -0 $pid 2>/dev/null; then echo STILL RUNNING; pkill -KILL -f 'variant_0000'; "
          "kill -KILL $pid; fi; wait $pid; echo exit=$?)",
      dir);
  EXPECT_EQ(r.out.find("STILL RUNNING"), std::string::npos) << r.out << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "s" / "variant_0000.nc.checkpoint")) << r.err;
  EXPECT_NE(r.err.find("continue with --resume"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("efficiency"), std::string::npos) << r.err;  // not for a stopped study
}

// A study stopped during a variant's compaction: the variant checkpoints its compaction, and
// `study --resume` continues it from there (its log says so) to the same run as a study that
// was never stopped.
TEST(Study, StoppedDuringAVariantsCompactionResumesItFromItsCheckpoint) {
  const auto dir = scratchDir("study-compaction");
  writeSmallScene(dir);
  // A compaction of about 200,000 steps that never settles (a few seconds), a short shear.
  writeStudy(dir, "s.ini",
             "[study]\nscene = small.ini\n[vary]\nseed = 1\n[set]\n"
             "shear.compaction_max_time = 0.05\nshear.compaction_tolerance = 1e-300\n"
             "shear.duration = 5e-4\nfluid.model = none\n");
  const CommandResult r = runShell(
      "(" + kExe +
          " study s.ini --checkpoint-interval 0.05 & pid=$!; "
          "for i in $(seq 600); do [ -e s/variant_0000.nc.checkpoint ] && break; sleep 0.05; "
          "done; kill -TERM $pid; wait $pid; echo exit=$?)",
      dir);
  EXPECT_NE(r.out.find("exit=143"), std::string::npos) << r.out << r.err;
  ASSERT_TRUE(std::filesystem::exists(dir / "s" / "variant_0000.nc.checkpoint")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "s" / "variant_0000.nc")) << "stopped in the shear";
  EXPECT_NE(slurp(dir / "s" / "variant_0000.log").find("during the compaction"), std::string::npos)
      << slurp(dir / "s" / "variant_0000.log");
  const CommandResult again = runShell(kExe + " study s.ini --resume", dir);
  ASSERT_EQ(again.exitCode, 0) << again.err;
  EXPECT_NE(again.err.find("1 done, 0 failed, 0 pending"), std::string::npos) << again.err;
  EXPECT_NE(slurp(dir / "s" / "variant_0000.log").find("resuming"), std::string::npos)
      << slurp(dir / "s" / "variant_0000.log");
  ASSERT_EQ(runShell(kExe + " study s.ini --out whole -q", dir).exitCode, 0);
  EXPECT_TRUE(dataOf(dir, "s/variant_0000.nc") == dataOf(dir, "whole/variant_0000.nc"));
}

TEST(Study, MpiRanksGiveTheSameRunsAsTheLocalPool) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const auto dir = scratchDir("study-mpi");
  writeSmallScene(dir);
  writeStudy(dir, "s.ini",
             "[study]\nscene = small.ini\n[vary]\nseed = 1:2\nfluid.model = grid, none\n"
             "[set]\nshear.duration = 1e-3\n");
  ASSERT_EQ(runShell(kExe + " study s.ini --out local -q", dir).exitCode, 0);
  const CommandResult r =
      runShell("ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -n 2 " +
                   kExe + " study s.ini --out mpi",
               dir);
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("on 2 MPI ranks"), std::string::npos) << r.err;
  for (int v = 0; v < 4; ++v) {
    const std::string name = "variant_000" + std::to_string(v) + ".nc";
    EXPECT_TRUE(dataOf(dir, "local/" + name) == dataOf(dir, "mpi/" + name)) << name;
  }
}

// MPI lives in a plugin that only a study under mpirun or srun loads: the executable itself maps
// no MPI library (analyze and simulate start without it), and a rank that cannot find the
// plugin stops with one line instead of running the whole study on its own.
TEST(Study, OnlyAStudyUnderMpiLoadsTheMpiPlugin) {
  const std::filesystem::path exe(kExe);
  if (!std::filesystem::exists(exe.parent_path() / "liqcrit_study_mpi.so"))
    GTEST_SKIP() << "built without MPI";
  const auto dir = scratchDir("study-mpi-plugin");
  const CommandResult deps = runShell("ldd " + kExe, dir);
  ASSERT_EQ(deps.exitCode, 0) << deps.err;
  EXPECT_NE(deps.out.find("libnetcdf"), std::string::npos) << deps.out;  // ldd lists them
  EXPECT_EQ(deps.out.find("libmpi"), std::string::npos) << deps.out;
  writeSmallScene(dir);
  writeStudy(dir, "s.ini", "[study]\nscene = small.ini\n[vary]\nseed = 1:2\n");
  std::filesystem::create_directory(dir / "bin");
  std::filesystem::copy_file(exe, dir / "bin" / "liqcrit",
                             std::filesystem::copy_options::overwrite_existing);
  // As a rank of two: the launcher's variable, without the plugin beside the copy.
  const CommandResult r =
      runShell("OMPI_COMM_WORLD_SIZE=2 bin/liqcrit study s.ini --out s -q", dir);
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("MPI plugin liqcrit_study_mpi.so is not installed"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "s" / "variant_0000.nc"));
}

}  // namespace
}  // namespace liqcrit::test
