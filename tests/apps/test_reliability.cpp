// Inputs that crashed liqcrit, read files it was not asked to read, or changed an answer
// silently: each now gives one line and a non-zero exit (or, where the input is valid, the
// right answer).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "run_command.hpp"

namespace liqcrit::test {
namespace {

const std::string kExe = LIQCRIT_EXE;

CommandResult liqcrit(const std::string& args, const std::filesystem::path& dir) {
  return runShell(kExe + " " + args, dir);
}

// Overflowing sizes and values reached the arc-length search as an empty surface (segfault).
TEST(Reliability, OverflowingSizesAndValuesAreRefused) {
  auto d = scratchDir("overflow");
  std::ofstream(d / "dx.csv") << "# units: Pa\n# sigma_n: 1\n# dx: 1e308 km\n1,2,3\n4,5,6\n";
  std::ofstream(d / "tiny.csv") << "# units: Pa\n# sigma_n: 1\n# dz: 5e-324 mm\n1,2,3\n4,5,6\n";
  std::ofstream(d / "big.csv") << "# units: Pa\n# sigma_n: 1\n1e308,1e308,1e308\n1e308,1,1\n";
  expectOneLineError(liqcrit("analyze dx.csv --criteria all", d), "'1e308 km'");
  expectOneLineError(liqcrit("analyze tiny.csv --criteria all", d), "'5e-324 mm'");
  expectOneLineError(liqcrit("analyze big.csv --criteria all", d), "would overflow");
  if (!havePython("netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  std::ofstream(d / "make.py")
      << "import netCDF4, numpy as np\n"
         "ds = netCDF4.Dataset('offset.nc', 'w')\n"
         "ds.createDimension('z', 2); ds.createDimension('x', 3)\n"
         "v = ds.createVariable('p', 'f8', ('z', 'x'))\n"
         "v.units = 'Pa'; v.add_offset = 1e308; v.set_auto_scale(False)\n"
         "v[:] = np.ones((2, 3)); ds.sigma_n = 1.0; ds.close()\n"
         "ds = netCDF4.Dataset('textscale.nc', 'w')\n"
         "ds.createDimension('z', 2); ds.createDimension('x', 3)\n"
         "v = ds.createVariable('p', 'f8', ('z', 'x'))\n"
         "v.units = 'Pa'; v.scale_factor = '0.1'; v.set_auto_scale(False)\n"
         "v[:] = np.ones((2, 3)); ds.sigma_n = 1.0; ds.close()\n";
  ASSERT_EQ(runShell("/usr/bin/python3 make.py", d).exitCode, 0);
  expectOneLineError(liqcrit("analyze offset.nc --criteria all", d), "would overflow");
  expectOneLineError(liqcrit("analyze textscale.nc", d), "'scale_factor' is text");
}

TEST(Reliability, ArcLengthSearchIsBoundedOnHugeRowCounts) {
  auto d = scratchDir("arc-rows");
  {
    std::ofstream f(d / "tall.csv");
    f << "# units: Pa\n# sigma_n: 1\n";
    for (int k = 0; k < 200000; ++k) f << (k % 7) << "," << (k % 5) << "," << (k % 3) << "\n";
  }
  // Quadratic in the rows only when periodic (one DP per start row): the map is read as a
  // periodic layer. Bounded by walls (the default for a CSV grid) it is one DP.
  expectOneLineError(liqcrit("analyze tall.csv --criteria arc --periodic yes -q", d),
                     "arc-length search");
  // The projected surface on the same map is fine (linear in rows for K = 1).
  auto r = liqcrit("analyze tall.csv --criteria surface --periodic yes -q", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

TEST(Reliability, ThreadCountIsBoundedByTheMachine) {
  auto d = scratchDir("threads");
  expectOneLineError(
      liqcrit("simulate " + sourceDir() + "/datasets/scenes/dry.ini --threads 100000", d),
      "--threads 100000");
  expectOneLineError(liqcrit("simulate " + sourceDir() + "/datasets/scenes/dry.ini --threads 0", d),
                     "--threads 0");
}

// A typo in the first data row made it a header that was dropped (the verdict changed).
TEST(Reliability, CsvTypoInTheFirstRowIsAnErrorAndBomIsAccepted) {
  auto d = scratchDir("csv-typo");
  std::ofstream(d / "typo.csv") << "# units: Pa\n# sigma_n: 3\n1,2.o,3\n4,5,6\n";
  expectOneLineError(liqcrit("analyze typo.csv", d), "line 3, field 2 '2.o' is not a number");
  std::ofstream(d / "header.csv") << "# units: Pa\n# sigma_n: 3\nx0,x1,x2\n1,2,3\n4,5,6\n";
  auto r = liqcrit("analyze header.csv --json h.json", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  std::ofstream(d / "bom.csv") << "\xEF\xBB\xBF# units: Pa\n# sigma_n: 3\n1,2,3\n4,5,6\n";
  r = liqcrit("analyze bom.csv --json b.json", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(slurp(d / "h.json").substr(slurp(d / "h.json").find("\"rank\"")),
            slurp(d / "b.json").substr(slurp(d / "b.json").find("\"rank\"")));
}

// HDF5 external raw storage, virtual datasets and external links made the reader open files
// the user never named (a crafted file printed the bytes of any local file).
TEST(Reliability, Hdf5DataOutsideTheFileIsRefused) {
  if (!havePython("h5py, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with h5py";
  auto d = scratchDir("h5-external");
  std::ofstream(d / "make.py")
      << "import h5py, numpy as np\n"
         "np.arange(12, dtype='<f8').tofile('secret.bin')\n"
         "with h5py.File('external.h5', 'w') as f:\n"
         "    ds = f.create_dataset('p', (3, 4), dtype='<f8', external=[('secret.bin', 0, 96)])\n"
         "    ds.dims[0].label = 'z'; ds.dims[1].label = 'x'; ds.attrs['units'] = 'Pa'\n"
         "    f.attrs['sigma_n'] = 1.0\n"
         "with h5py.File('src.h5', 'w') as f:\n"
         "    f['p'] = np.ones((3, 4))\n"
         "with h5py.File('link.h5', 'w') as f:\n"
         "    f['p'] = h5py.ExternalLink('src.h5', '/p')\n"
         "    f.attrs['sigma_n'] = 1.0\n"
         "layout = h5py.VirtualLayout(shape=(3, 4), dtype='f8')\n"
         "layout[:] = h5py.VirtualSource('src.h5', 'p', shape=(3, 4))\n"
         "with h5py.File('virtual.h5', 'w') as f:\n"
         "    f.create_virtual_dataset('p', layout)\n"
         "    f.attrs['sigma_n'] = 1.0\n";
  ASSERT_EQ(runShell("/usr/bin/python3 make.py", d).exitCode, 0);
  expectOneLineError(liqcrit("analyze external.h5 --dims z,x", d), "external files");
  expectOneLineError(liqcrit("analyze link.h5 --dims z,x", d), "external link");
  expectOneLineError(liqcrit("analyze virtual.h5 --dims z,x", d), "virtual dataset");
}

// validate's run reader opened run files with none of the map reader's checks: a classic
// header whose name length said 23 GB reached libnetcdf's allocator (out of memory under the
// fuzzer), and an HDF5 external link in a netCDF-4 run was open to follow (found by fuzz_run).
TEST(Reliability, ValidateChecksARunFileBeforeLibnetcdfOpensIt) {
  auto d = scratchDir("run-header");
  {
    std::string h("CDF\x05", 4);
    h += std::string(8, '\0');                             // numrecs
    h += std::string("\0\0\0\x0A", 4);                     // NC_DIMENSION
    h += std::string("\0\0\0\0\0\0\0\x01", 8);             // one dimension
    h += std::string("\0\0\0\x05\x74\0\0\0", 8) + "time";  // its name: 23,420,600,320 bytes
    h += std::string(64, '\0');
    std::ofstream(d / "damaged.nc", std::ios::binary) << h;
  }
  expectOneLineError(liqcrit("validate damaged.nc", d),
                     "run damaged.nc: corrupt or truncated netCDF header");
  if (!havePython("h5py, netCDF4, numpy")) GTEST_SKIP() << "no /usr/bin/python3 with h5py";
  std::ofstream(d / "make.py")
      << "import h5py, netCDF4, numpy as np\n"
         "with h5py.File('secret.h5', 'w') as f:\n"
         "    f['x'] = np.arange(4.0)\n"
         "ds = netCDF4.Dataset('linked.nc', 'w')\n"
         "ds.createDimension('time', 4)\n"
         "for n in ('time', 'mu_a'): ds.createVariable(n, 'f8', ('time',))[:] = np.arange(4.0)\n"
         "ds.liqcrit_schema = 'run'; ds.sigma_n = 1.0; ds.close()\n"
         "with h5py.File('linked.nc', 'a') as f:\n"
         "    f['p_mean'] = h5py.ExternalLink('secret.h5', '/x')\n";
  ASSERT_EQ(runShell("/usr/bin/python3 make.py", d).exitCode, 0);
  expectOneLineError(liqcrit("validate linked.nc", d), "external link");
}

// A full disk or a closed stdout gave exit 0 with a truncated result; --out segfaulted at exit.
TEST(Reliability, FullDiskAndFullStdoutFailWithOneLine) {
  auto d = scratchDir("full");
  const std::string map = sourceDir() + "/datasets/maps/band_series.nc";
  // The redirection inside sh -c, since runShell itself captures stdout.
  auto r = runShell("sh -c '" + kExe + " analyze " + map + " > /dev/full'", d);
  expectOneLineError(r, "stdout: write failed");
  r = runShell("sh -c '" + kExe + " analyze " + map + " --json - > /dev/full'", d);
  expectOneLineError(r, "stdout: write failed");
  r = liqcrit("analyze " + map + " -q --json /dev/full", d);
  expectOneLineError(r, "--json /dev/full: write failed");
  // A small file system that fills up: no signal, no file under the final name.
  const auto small = d / "small";
  std::filesystem::create_directories(small);
  if (std::system(
          ("mount -t tmpfs -o size=64k tmpfs " + small.string() + " 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (not root?)";
  r = liqcrit("analyze " + map + " -q --out small/r.nc", d);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(small / "r.nc"));
  std::filesystem::remove(small / "r.nc.partial");
  r = liqcrit("analyze " + map + " -q --json small/r.json", d);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(small / "r.json"));
  EXPECT_EQ(std::system(("umount " + small.string()).c_str()), 0);
}

TEST(Reliability, AnOutputThatNamesAnInputIsRefused) {
  auto d = scratchDir("overwrite");
  std::ofstream(d / "in.csv") << "# units: Pa\n# sigma_n: 3\n1,2\n3,4\n";
  const std::string before = slurp(d / "in.csv");
  expectOneLineError(liqcrit("analyze in.csv --json in.csv", d), "is the input file");
  expectOneLineError(liqcrit("analyze in.csv --out ./in.csv", d), "is the input file");
  EXPECT_EQ(slurp(d / "in.csv"), before);
  std::filesystem::copy(sourceDir() + "/datasets/scenes/dry.ini", d / "s.ini");
  expectOneLineError(liqcrit("simulate s.ini --out s.ini", d), "is the input file");
}

// SIGTERM (a cluster's wall-time limit) closes the run file cleanly: every record so far, the
// file marked complete and `stopped_early`, exit 128 + 15; analyze reads a run while it is being
// written.
TEST(Reliability, SigtermClosesTheRunFileAndRunsCanBeReadWhileWritten) {
  auto d = scratchDir("sigterm");
  const std::string scene = sourceDir() + "/datasets/scenes/drained.ini";
  const std::string args =
      " simulate " + scene +
      " --set grains.columns=8 --set grains.rows=12 --set shear.compaction_max_time=0.005"
      " --set shear.duration=50 --set output.frame_interval=0.002"
      " --set output.grain_snapshots=false --out live.nc -q";
  const std::string script = kExe + args + " 2>sim.err & pid=$!; " +
                             "for i in $(seq 1 300); do sleep 0.1; " + kExe +
                             " analyze live.nc --criteria planar -q --json live.json 2>an.err && "
                             "break; done; kill -TERM $pid; wait $pid; echo $? > sim.rc";
  runShell("bash -c '" + script + "'", d);
  EXPECT_EQ(slurp(d / "sim.rc"), "143\n") << slurp(d / "sim.err");
  EXPECT_NE(slurp(d / "sim.err").find("stopped by SIGTERM"), std::string::npos);
  EXPECT_NE(slurp(d / "an.err").find("not marked complete"), std::string::npos)
      << slurp(d / "an.err");
  EXPECT_NE(slurp(d / "live.json").find("\"frames\""), std::string::npos);
  auto r = liqcrit("analyze live.nc --criteria planar -q --json after.json", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("not marked complete"), std::string::npos) << r.err;
  if (!havePython("netCDF4")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  auto p = runShell(
      "/usr/bin/python3 -c \"import netCDF4; d = netCDF4.Dataset('live.nc'); "
      "assert d.liqcrit_complete == 'yes' and d.stopped_early.startswith('SIGTERM'); "
      "assert len(d['time']) > 0\"",
      d);
  EXPECT_EQ(p.exitCode, 0) << p.err;
}

TEST(Reliability, MessagesAreShortAndNanIsNan) {
  auto d = scratchDir("messages");
  std::ofstream(d / "u.csv") << "# units: " << std::string(300, 'k')
                             << "\n# sigma_n: 1\n1,2\n3,4\n";
  auto r = liqcrit("analyze u.csv", d);
  expectOneLineError(r, "units 'kkk");
  EXPECT_LT(r.err.size(), 250u) << r.err;
  // A column with no valid cell: no admissible surface; the table says nan, not '-'.
  std::ofstream(d / "m.csv") << "# units: Pa\n# sigma_n: 1\n1,nan,3\n4,nan,6\n";
  r = liqcrit("analyze m.csv --criteria surface", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string row = r.out.substr(r.out.find("\n0 ") + 1);
  EXPECT_NE(row.substr(0, row.find('\n')).find("nan"), std::string::npos) << r.out;
  if (!havePython("netCDF4")) GTEST_SKIP() << "no /usr/bin/python3 with netCDF4";
  // A small file that declares a huge dataset is refused before any allocation.
  std::ofstream(d / "make.py")
      << "import netCDF4\n"
         "d = netCDF4.Dataset('huge.nc', 'w')\n"
         "d.createDimension('z', 1000000); d.createDimension('x', 1000000)\n"
         "v = d.createVariable('p', 'f4', ('z', 'x'), chunksizes=(1000, 1000), zlib=True)\n"
         "v.units = 'Pa'; d.sigma_n = 1.0; d.close()\n";
  ASSERT_EQ(runShell("/usr/bin/python3 make.py", d).exitCode, 0);
  ASSERT_LT(std::filesystem::file_size(d / "huge.nc"), 100000u);
  expectOneLineError(liqcrit("analyze huge.nc", d), "larger than this machine can analyse");
}

// --isolate: the same results from a child process; its limits turn exhaustion into one line.
TEST(Reliability, IsolateGivesTheSameResultsAndEnforcesItsLimits) {
  auto d = scratchDir("isolate");
  const std::string map = sourceDir() + "/datasets/maps/band_series.nc";
  ASSERT_EQ(liqcrit("analyze " + map + " -q --json plain.json", d).exitCode, 0);
  auto r = liqcrit("analyze " + map + " -q --isolate --json isolated.json", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(slurp(d / "plain.json"), slurp(d / "isolated.json"));
  expectOneLineError(liqcrit("analyze " + map + " --isolate --isolate-seconds -1", d),
                     "--isolate-seconds");
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer reserves terabytes of address space: an RLIMIT_AS limit cannot apply.
  GTEST_SKIP() << "the address-space limit is not testable under AddressSanitizer";
#endif
  {
    std::ofstream f(d / "big.csv");
    f << "# units: Pa\n# sigma_n: 1\n";
    for (int k = 0; k < 1500; ++k) {
      for (int i = 0; i < 1500; ++i) f << (i ? "," : "") << ((k * 7 + i * 13) % 101);
      f << "\n";
    }
  }
  r = liqcrit("analyze big.csv -q --isolate --isolate-memory 100000000", d);
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// A small dry layer stopped early, so that RUN.nc.checkpoint is left beside RUN.nc; or stopped
// during its compaction (kInCompaction), so that the checkpoint is one of the compaction's.
const std::string kSmallScene =
    " --set grains.columns=8 --set grains.rows=4 --set shear.compaction_max_time=0.002"
    " --set shear.duration=2e-3 --set output.frame_interval=1e-3 -q";
const std::string kSmallStopped = kSmallScene + " --stop-at 5e-4";
const std::string kInCompaction = kSmallScene + " --stop-at-step 1024";

void stoppedRun(const std::filesystem::path& dir, const std::string& out,
                const std::string& stop = kSmallStopped) {
  const auto r =
      liqcrit("simulate " + sourceDir() + "/datasets/scenes/dry.ini" + stop + " --out " + out, dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(dir / (out + ".checkpoint")));
}

// Rewrites block `name` of a checkpoint: its first 4-byte element set to `value` (a u32), then
// the checksum recomputed, as a crafted (not damaged) file would be.
const char* kPatchCheckpoint =
    "import struct, sys\n"
    "path, name, value = sys.argv[1], sys.argv[2].encode(), int(sys.argv[3])\n"
    "b = bytearray(open(path, 'rb').read())\n"
    "at = len(b'liqcrit-checkpoint 3\\n')\n"
    "while True:\n"
    "    n = struct.unpack_from('<I', b, at)[0]; key = bytes(b[at + 4:at + 4 + n]); at += 4 + n\n"
    "    size, count = struct.unpack_from('<IQ', b, at); at += 12\n"
    "    if key == name:\n"
    "        struct.pack_into('<I', b, at, value); break\n"
    "    at += size * count\n"
    "body = len(b) - 32\n"
    "h = 1469598103934665603\n"
    "for c in b[:body]: h = ((h ^ c) * 1099511628211) % (1 << 64)\n"
    "struct.pack_into('<Q', b, body + 24, h)\n"
    "open(path, 'wb').write(b)\n";

// Checkpoints were read as trusted: a bit flipped in an array was resumed from silently.
TEST(Reliability, ACheckpointWithAFlippedBitIsRefused) {
  auto d = scratchDir("checkpoint-bitflip");
  for (const std::string& stop : {kSmallStopped, kInCompaction}) {
    stoppedRun(d, "run.nc", stop);
    {
      std::fstream f(d / "run.nc.checkpoint", std::ios::in | std::ios::out | std::ios::binary);
      f.seekg(0, std::ios::end);
      const auto size = static_cast<std::streamoff>(f.tellg());
      f.seekg(size / 2);
      char c = 0;
      f.get(c);
      f.seekp(size / 2);
      f.put(static_cast<char>(c ^ 0x10));
    }
    expectOneLineError(liqcrit("simulate --resume run.nc", d),
                       "run.nc.checkpoint: checksum mismatch (damaged file?)");
    std::filesystem::remove(d / "run.nc");
  }
}

// An out-of-range pair or grain index in a checkpoint was a write out of bounds on --resume
// (checkpoints of the shear and of the compaction alike).
TEST(Reliability, ACheckpointWithAnOutOfRangeIndexIsRefused) {
  auto d = scratchDir("checkpoint-index");
  std::ofstream(d / "patch.py") << kPatchCheckpoint;
  for (const std::string& stop : {kSmallStopped, kInCompaction}) {
    std::filesystem::remove(d / "run.nc");
    stoppedRun(d, "run.nc", stop);
    std::filesystem::copy_file(d / "run.nc.checkpoint", d / "good.checkpoint",
                               std::filesystem::copy_options::overwrite_existing);
    const struct {
      const char* block;
      const char* value;
      const char* needle;
    } cases[] = {{"pair_i", "4000000000", "pair_i, pair_j: pair 0 has grain indices out of range"},
                 {"pair_j", "123456", "pair_i, pair_j: pair 0 has grain indices out of range"},
                 {"pair_second", "99999", "pair_second: pair index 99999 out of range"},
                 {"id", "77777", "id: grain id 77777 out of range"},
                 {"pair_first_begin", "5", "pair_first_begin: does not span the pair list"},
                 {"n_free", "1", "n_free + n_bottom + n_top is not the grain count"},
                 {"run_phase", "7", "block run_phase: unknown phase 7"}};
    for (const auto& c : cases) {
      std::filesystem::copy_file(d / "good.checkpoint", d / "run.nc.checkpoint",
                                 std::filesystem::copy_options::overwrite_existing);
      ASSERT_EQ(runShell(std::string("/usr/bin/python3 patch.py run.nc.checkpoint ") + c.block +
                             " " + c.value,
                         d)
                    .exitCode,
                0);
      expectOneLineError(liqcrit("simulate --resume run.nc", d), c.needle);
    }
  }
}

// A checkpoint copied beside another run continued that run's records under the wrong label.
TEST(Reliability, ACheckpointCopiedBesideAnotherRunIsRefused) {
  auto d = scratchDir("checkpoint-other-run");
  std::filesystem::create_directories(d / "a");
  std::filesystem::create_directories(d / "b");
  stoppedRun(d, "a/run.nc");
  stoppedRun(d, "b/run.nc");
  std::filesystem::copy_file(d / "a/run.nc.checkpoint", d / "b/run.nc.checkpoint",
                             std::filesystem::copy_options::overwrite_existing);
  expectOneLineError(liqcrit("simulate --resume b/run.nc", d),
                     "checkpoint b/run.nc.checkpoint belongs to another run: its run_id");
  // Copied beside a run of another name: its records are named in it.
  std::filesystem::copy_file(d / "a/run.nc.checkpoint", d / "b/other.nc.checkpoint");
  std::filesystem::copy_file(d / "a/run.nc", d / "b/other.nc");
  expectOneLineError(liqcrit("simulate --resume b/other.nc", d),
                     "belongs to another run: its records are in run.nc, not other.nc");
  // The checkpoint's own run still resumes.
  const auto r = liqcrit("simulate --resume a/run.nc -q", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

// A rerun into the same --out or --save-packing destroyed the earlier file silently.
TEST(Reliability, SimulateDoesNotReplaceAnExistingFileUnlessAsked) {
  auto d = scratchDir("no-overwrite");
  const std::string scene = sourceDir() + "/datasets/scenes/dry.ini";
  std::ofstream(d / "run.nc") << "earlier";
  std::ofstream(d / "p.txt") << "earlier";
  expectOneLineError(liqcrit("simulate " + scene + " --out run.nc", d),
                     "--out run.nc: exists (--overwrite replaces it)");
  expectOneLineError(liqcrit("simulate " + scene + " --save-packing p.txt", d),
                     "--save-packing p.txt: exists");
  EXPECT_EQ(slurp(d / "run.nc"), "earlier");
  EXPECT_EQ(slurp(d / "p.txt"), "earlier");
  // A refused run writes nothing, not even its lock file.
  expectOneLineError(liqcrit("simulate --resume none.nc", d), "no checkpoint");
  EXPECT_FALSE(std::filesystem::exists(d / "run.nc.lock"));
  EXPECT_FALSE(std::filesystem::exists(d / "none.nc.lock"));
  const auto r = liqcrit("simulate " + scene + kSmallStopped + " --out run.nc --overwrite", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(slurp(d / "run.nc"), "earlier");
}

// validate RUN.nc --json RUN.nc replaced the run it was reading.
TEST(Reliability, ValidateRefusesAnOutputThatIsOneOfItsRuns) {
  auto d = scratchDir("validate-overwrite");
  std::ofstream(d / "run.nc") << "not a run";
  expectOneLineError(liqcrit("validate run.nc --json run.nc", d), "is the input file");
  expectOneLineError(liqcrit("validate run.nc --out ./run.nc", d), "is the input file");
  EXPECT_EQ(slurp(d / "run.nc"), "not a run");
}

// Output paths inside scene and study files wrote anywhere (an absolute path, "../.."); the
// study's scene path pointing at another file printed that file's first line.
TEST(Reliability, PathsInSceneAndStudyFilesStayInTheirFolder) {
  auto d = scratchDir("confined");
  const std::string scene = sourceDir() + "/datasets/scenes/dry.ini";
  std::filesystem::copy(scene, d / "s.ini");
  std::ofstream(d / "s.ini", std::ios::app) << "[output]\npacking = ../escaped.txt\n";
  expectOneLineError(liqcrit("simulate s.ini", d),
                     "output.packing = ../escaped.txt: a path in a file must be relative");
  std::ofstream(d / "abs.ini") << "[study]\nscene = " << scene << "\noutput = /tmp/elsewhere\n";
  expectOneLineError(liqcrit("study abs.ini --dry-run", d),
                     "[study] output = /tmp/elsewhere: a path in a study file must be relative");
  std::ofstream(d / "up.ini") << "[study]\nscene = " << scene
                              << "\n[set]\noutput.packing = a/../../x.txt\n";
  expectOneLineError(liqcrit("study up.ini --dry-run", d), "[set] output.packing = a/../../x.txt");
  std::ofstream(d / "secret.txt") << "the secret first line\n";
  std::ofstream(d / "other.ini") << "[study]\nscene = secret.txt\n";
  const auto r = liqcrit("study other.ini --dry-run", d);
  expectOneLineError(r, "line 1 is not 'key = value'");
  EXPECT_EQ(r.err.find("secret first"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.parent_path() / "escaped.txt"));
}

// A study of one small dry variant (seed 1), fast enough for the tests.
void writeTinyStudy(const std::filesystem::path& d, const std::string& extra = "") {
  std::ofstream(d / "s.ini") << "[study]\nscene = " << sourceDir()
                             << "/datasets/scenes/dry.ini\n[set]\ngrains.columns = 8\n"
                                "grains.rows = 4\nshear.compaction_max_time = 0.002\n"
                                "shear.duration = 2e-3\n"
                             << extra << "[vary]\nseed = 1:1\n";
}

// A relative packing path in a scene file, and a study's output folder or packing paths, were
// taken relative to the folder the command ran in, not to the file that named them.
TEST(Reliability, RelativePathsInSceneAndStudyFilesResolveFromTheirFolder) {
  auto d = scratchDir("file-relative");
  std::filesystem::create_directories(d / "scenes");
  std::filesystem::create_directories(d / "studies");
  const std::string dry = sourceDir() + "/datasets/scenes/dry.ini";
  const std::string small =
      " --set grains.columns=8 --set grains.rows=4 --set shear.compaction_max_time=0.002"
      " --set shear.duration=1e-3 -q";
  std::ofstream(d / "scenes/save.ini") << slurp(dry) << "\n[output]\npacking = p.txt\n";
  std::ofstream(d / "scenes/load.ini") << slurp(dry) << "\n[grains]\npacking = p.txt\n";
  // The scene's output.packing goes beside the scene; its grains.packing is read from there.
  auto r = liqcrit("simulate scenes/save.ini" + small, d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "scenes/p.txt"));
  EXPECT_FALSE(std::filesystem::exists(d / "p.txt"));
  r = liqcrit("simulate scenes/load.ini" + small + " --out run.nc", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "run.nc"));  // the command line's paths: from here
  // A path on the command line stays relative to the current folder.
  r = liqcrit("simulate scenes/save.ini" + small + " --save-packing here.txt", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "here.txt"));
  // A study's output folder and its [set] packing paths: from the study file's folder.
  const std::string sizes =
      "grains.columns = 8\ngrains.rows = 4\nshear.compaction_max_time = 0.002\n"
      "shear.duration = 1e-3\n";
  std::ofstream(d / "studies/a.ini") << "[study]\nscene = ../scenes/load.ini\noutput = out\n[set]\n"
                                     << sizes << "[vary]\nseed = 1:1\n";
  r = liqcrit("study studies/a.ini -q", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "studies/out/variant_0000.nc"));
  EXPECT_FALSE(std::filesystem::exists(d / "out"));
  std::filesystem::copy_file(d / "scenes/p.txt", d / "studies/mine.txt");
  std::ofstream(d / "studies/b.ini") << "[study]\nscene = " << dry << "\n[set]\n"
                                     << sizes << "output.packing = saved.txt\n[vary]\nseed = 1:1\n";
  std::ofstream(d / "studies/c.ini") << "[study]\nscene = " << dry << "\noutput = c_out\n[set]\n"
                                     << sizes << "[vary]\ngrains.packing = mine.txt\n";
  r = liqcrit("study studies/b.ini -q", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "studies/saved.txt"));
  EXPECT_FALSE(std::filesystem::exists(d / "saved.txt"));
  // Without an output key, the folder is the study's stem in the current folder (as --out).
  EXPECT_TRUE(std::filesystem::exists(d / "b/variant_0000.nc"));
  r = liqcrit("study studies/c.ini -q", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "studies/c_out/variant_0000.nc"))
      << slurp(d / "studies/c_out/variant_0000.log");
}

// study --resume continued a study whose file had changed: its variants were mislabelled.
TEST(Reliability, AStudyResumedAfterItsFileChangedIsRefused) {
  auto d = scratchDir("study-changed");
  writeTinyStudy(d);
  auto r = liqcrit("study s.ini --out out -q", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = liqcrit("study s.ini --out out -q --resume", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  writeTinyStudy(d, "contact.friction = 0.4\n");
  expectOneLineError(liqcrit("study s.ini --out out -q --resume", d),
                     "--resume: s.ini or its scene changed since out was started");
}

// Two processes on one study folder or one run wrote the same files.
TEST(Reliability, AStudyOrRunInUseIsRefused) {
  auto d = scratchDir("in-use");
  writeTinyStudy(d);
  std::filesystem::create_directories(d / "out");
  auto r =
      runShell("bash -c 'exec 9>out/study.lock; flock 9; " + kExe + " study s.ini --out out'", d);
  expectOneLineError(r, "--out out is in use by another liqcrit process");
  stoppedRun(d, "run.nc");
  r = runShell("bash -c 'exec 9>run.nc.lock; flock 9; " + kExe + " simulate --resume run.nc'", d);
  expectOneLineError(r, "--resume run.nc is in use by another liqcrit process");
}

// SIGKILL to a study left its variants running as orphans; a variant killed by a signal was
// recorded as failed for good (never retried by --resume).
TEST(Reliability, AKilledStudyLeavesNoVariantRunningAndAKilledVariantIsRetried) {
  auto d = scratchDir("study-killed");
  writeTinyStudy(d);
  {  // the same study with a long shear, so that its variant is running when it is killed
    std::string text = slurp(d / "s.ini");
    text.replace(text.find("shear.duration = 2e-3"), 21, "shear.duration = 50");
    std::ofstream(d / "s.ini") << text;
  }
  const std::string findChild =
      "child=; for i in $(seq 1 100); do sleep 0.1; child=$(pgrep -P $pid); "
      "[ -n \"$child\" ] && break; done; sleep 0.5; ";
  std::string script = kExe + " study s.ini --out out -q & pid=$!; " + findChild +
                       "kill -KILL $pid; wait $pid; "
                       "for i in $(seq 1 100); do kill -0 $child 2>/dev/null || break; sleep 0.1; "
                       "done; if kill -0 $child 2>/dev/null; then echo orphan; kill -KILL $child; "
                       "else echo gone; fi";
  auto r = runShell("bash -c '" + script + "'", d);
  EXPECT_EQ(r.out, "gone\n") << r.out << r.err;
  // The variant killed (the study alive): recorded as pending, so --resume runs it again.
  std::filesystem::remove_all(d / "out");
  script = kExe + " study s.ini --out out & pid=$!; " + findChild +
           "kill -KILL $child; wait $pid; echo $?";
  r = runShell("bash -c '" + script + "'", d);
  EXPECT_NE(r.err.find("0 failed, 1 pending"), std::string::npos) << r.err;
  EXPECT_NE(slurp(d / "out/variant_0000.result").find("status pending"), std::string::npos)
      << slurp(d / "out/variant_0000.result");
}

// A study written before kills were retried recorded a variant killed by a signal as
// "status failed" / "error killed by signal 9": --resume left it failed for good.
TEST(Reliability, AnOldStudyVariantKilledBySignalIsRetriedOnResume) {
  auto d = scratchDir("study-old-killed");
  writeTinyStudy(d);
  auto r = liqcrit("study s.ini --out out -q", d);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::string text = slurp(d / "out/variant_0000.result");
  ASSERT_NE(text.find("status done"), std::string::npos) << text;
  text.replace(text.find("status done"), 11, "status failed");
  text.replace(text.find("error "), std::string::npos, "error killed by signal 9\n");
  std::ofstream(d / "out/variant_0000.result") << text;
  r = liqcrit("study s.ini --out out --resume", d);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("variant 0 (seed=1) done"), std::string::npos) << r.err;
  EXPECT_NE(slurp(d / "out/variant_0000.result").find("status done"), std::string::npos)
      << slurp(d / "out/variant_0000.result");
}

// [vary] seed = A:INT64_MAX stepped past the end and wrapped around (an endless loop).
TEST(Reliability, AVaryRangeEndingAtTheLargestIntegerEnds) {
  auto d = scratchDir("vary-max");
  std::ofstream(d / "s.ini") << "[study]\nscene = " << sourceDir()
                             << "/datasets/scenes/dry.ini\n[vary]\n"
                                "seed = 9223372036854775806:9223372036854775807\n";
  const auto r = runShell("timeout 20 " + kExe + " study s.ini --dry-run", d);
  EXPECT_NE(r.exitCode, 124) << "the range did not end";
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("2 variants"), std::string::npos) << r.out << r.err;
}

// A full disk during simulate --out gave a generic HDF5 error and left a cut-short run file
// under its final name.
TEST(Reliability, SimulateOnAFullDiskSaysSoAndLeavesNoRunFile) {
  auto d = scratchDir("sim-full");
  const auto small = d / "small";
  std::filesystem::create_directories(small);
  if (std::system(
          ("mount -t tmpfs -o size=64k tmpfs " + small.string() + " 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here (not root?)";
  const auto r = liqcrit("simulate " + sourceDir() +
                             "/datasets/scenes/dry.ini --set grains.columns=8 --set grains.rows=4"
                             " --set shear.compaction_max_time=0.002 --set shear.duration=0.05"
                             " --set output.frame_interval=1e-4 -q --out small/run.nc",
                         d);
  // (The compaction's "not settled" warning of this short scene comes first.)
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("\nliqcrit: --out small/run.nc: no space left on device"), std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(small / "run.nc"));
  EXPECT_FALSE(std::filesystem::exists(small / "run.nc.checkpoint.partial"));
  EXPECT_EQ(std::system(("umount " + small.string()).c_str()), 0);
}

// --isolate-memory 1 reported a valid file as damaged.
TEST(Reliability, AnAbsurdIsolateMemoryIsRefused) {
  auto d = scratchDir("isolate-floor");
  const std::string map = sourceDir() + "/datasets/maps/band_series.nc";
  expectOneLineError(liqcrit("analyze " + map + " -q --isolate --isolate-memory 1", d),
                     "--isolate-memory 1: below the floor of 64 MiB");
}

// SIGHUP (a closed terminal or ssh session) killed a run without closing its file.
TEST(Reliability, SighupStopsASimulationLikeSigterm) {
  auto d = scratchDir("sighup");
  const std::string script =
      kExe + " simulate " + sourceDir() +
      "/datasets/scenes/dry.ini --set grains.columns=8 --set grains.rows=4"
      " --set shear.compaction_max_time=0.002 --set shear.duration=50 -q --out run.nc 2>sim.err &"
      " pid=$!; for i in $(seq 1 100); do sleep 0.1; [ -f run.nc ] && break; done; sleep 0.3;"
      " kill -HUP $pid; wait $pid; echo $? > sim.rc";
  runShell("bash -c '" + script + "'", d);
  EXPECT_EQ(slurp(d / "sim.rc"), "129\n") << slurp(d / "sim.err");
  EXPECT_NE(slurp(d / "sim.err").find("stopped by SIGHUP"), std::string::npos)
      << slurp(d / "sim.err");
  EXPECT_TRUE(std::filesystem::exists(d / "run.nc.checkpoint"));
}

// A 5,000-character value was echoed whole in the error line.
TEST(Reliability, LongValuesAreCutInMessages) {
  auto d = scratchDir("long-values");
  const std::string scene = sourceDir() + "/datasets/scenes/dry.ini";
  const std::string huge(5000, '7');
  auto r = liqcrit("simulate " + scene + " --set grains.rows=x" + huge, d);
  expectOneLineError(r, "grains.rows = 'x777");
  EXPECT_LT(r.err.size(), 400u) << r.err.size();
  EXPECT_NE(r.err.find("..."), std::string::npos) << r.err.substr(0, 200);
  r = liqcrit("simulate " + scene + " --set " + huge, d);
  expectOneLineError(r, "--set '777");
  EXPECT_LT(r.err.size(), 400u) << r.err.size();
}

// A 5,000-character --var (and every other option value of analyze, validate and study) was
// echoed whole in the error line: by the library's messages and by Boost's.
TEST(Reliability, LongOptionValuesAreCutInAnalyzeMessages) {
  auto d = scratchDir("long-options");
  const std::string map = sourceDir() + "/datasets/maps/band_series.nc";
  const std::string csv = sourceDir() + "/datasets/maps/small_grid.csv";
  const std::string huge(5000, 'y');
  const std::pair<std::string, std::string> cases[] = {
      {"analyze " + map + " --var " + huge, "no variable 'yyy"},
      {"analyze " + map + " --var=" + huge, "no variable 'yyy"},
      {"analyze " + map + " --sigma-n " + huge, "--sigma-n: 'yyy"},
      {"analyze " + map + " --sigma-n '2.4 " + huge + "'", "--sigma-n"},
      {"analyze " + map + " --units " + huge, "--units"},
      {"analyze " + map + " --frames " + huge + ":3", "--frames 'yyy"},
      {"analyze " + map + " --frames " + huge, "--frames 'yyy"},
      {"analyze " + map + " --criteria p_mean," + huge, "unknown criterion 'yyy"},
      {"analyze " + map + " --mask " + huge, "--mask 'yyy"},
      {"analyze " + map + " --periodic " + huge, "--periodic 'yyy"},
      {"analyze " + map + " --dims time,z," + huge, "yyy"},
      {"analyze " + map + " --tolerance " + huge, "for option '--tolerance' is invalid"},
      {"analyze " + map + " --slope " + huge, "for option '--slope' is invalid"},
      {"analyze " + map + " --isolate-seconds " + huge, "for option '--isolate-seconds'"},
      {"analyze " + map + " --figure " + huge, "--figure yyy"},
      // An output name longer than the file system allows: named as such, not libnetcdf's
      // "Permission denied".
      {"analyze " + map + " --out " + huge, "a file name of 5000 characters is longer"},
      {"analyze " + map + " --json " + huge, "a file name of 5000 characters is longer"},
      {"analyze " + map + " --out " + huge + "/x.nc", "a folder name of 5000 characters"},
      {"validate " + sourceDir() + "/datasets/runs/undrained_seed1.nc --out " + huge,
       "a file name of 5000 characters is longer"},
      {"analyze " + map + " --" + huge, "unrecognised option '--yyy"},
      {"analyze " + csv + " --sigma-n " + huge, "--sigma-n: 'yyy"},
      {"analyze " + huge, "yyy"},
      {huge, "unknown command 'yyy"},
      {"validate " + sourceDir() + "/datasets/runs/undrained_seed1.nc --null " + huge,
       "--null yyy"},
      {"validate " + sourceDir() + "/datasets/runs/undrained_seed1.nc --window " + huge,
       "for option '--window'"},
      {"study " + sourceDir() + "/datasets/studies/drained_seeds.ini --dry-run --jobs " + huge,
       "--jobs"},
  };
  for (const auto& [args, needle] : cases) {
    SCOPED_TRACE(args.substr(0, 120));
    const auto r = liqcrit(args, d);
    expectOneLineError(r, needle);
    EXPECT_LT(r.err.size(), 400u) << r.err.substr(0, 300);
    EXPECT_NE(r.err.find("..."), std::string::npos) << r.err.substr(0, 300);
  }
}

}  // namespace
}  // namespace liqcrit::test
