// CSV grids: rows are z from the bottom (row 0 of the file is z index 0), columns are x.
#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "liqcrit/io/frames.hpp"

namespace liqcrit::test {
namespace {

TEST(Csv, CommaGridWithHeaderCommentsAndMissingCells) {
  TempDir dir;
  const std::string path = dir.file("g.csv");
  writeText(path,
            "# units: kPa\n# dx = 2 mm\n# dz: 0.001\n# sigma_n: 2.4 MPa\n"
            "x0,x1,x2\n1,2,3\r\n4,,nan\n7,8,9\n");
  auto src = io::openFrames(path);
  EXPECT_EQ(src->format(), "csv");
  ASSERT_EQ(src->frameCount(), 1u);
  const Grid& g = src->grid();
  ASSERT_EQ(g.nz(), 3u);
  ASSERT_EQ(g.nx(), 3u);
  EXPECT_EQ(g.x.centres[1], 3e-3);  // centres at (i + 1/2) dx
  EXPECT_EQ(g.z.centres[0], 0.5e-3);
  EXPECT_FALSE(g.x.periodic);  // no `# periodic` line: a bounded (walled) map
  ASSERT_EQ(src->sigmaN().size(), 1u);
  EXPECT_EQ(src->sigmaN()[0], 2.4e6);
  const Frame f = src->read(0);
  EXPECT_EQ(f.values[g.index(0, 0, 2)], 3e3);  // first data row is the bottom row
  EXPECT_EQ(f.values[g.index(2, 0, 0)], 7e3);
  EXPECT_TRUE(isMissing(f.values[g.index(1, 0, 1)]));
  EXPECT_TRUE(isMissing(f.values[g.index(1, 0, 2)]));
  EXPECT_EQ(*f.sigmaN, 2.4e6);
}

TEST(Csv, WhitespaceAndSemicolonSeparated) {
  TempDir dir;
  const std::string a = dir.file("a.txt"), b = dir.file("b.csv");
  writeText(a, "1 2\t3\n  4 5 6\n\n");
  writeText(b, "# periodic: no\n1;2;3\n4;5;6\n");
  const Frame fa = io::openFrames(a)->read(0);
  EXPECT_EQ(fa.values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  auto sb = io::openFrames(b);
  EXPECT_FALSE(sb->grid().x.periodic);
  EXPECT_EQ(sb->read(0).values, fa.values);
  io::ReadOptions o;
  o.periodic = true;
  EXPECT_TRUE(io::openFrames(b, o)->grid().x.periodic);
}

TEST(Csv, RaggedRowsAndTextAreRejectedWithLineNumbers) {
  TempDir dir;
  const std::string ragged = dir.file("r.csv"), text = dir.file("t.txt"), bad = dir.file("u.csv");
  writeText(ragged, "1,2,3\n4,5\n");
  writeText(text, "Dear reader,\nthis is a letter.\n");
  writeText(bad, "# units: m/s\n1,2\n");
  expectMessage(inputErrorOf([&] { io::openFrames(ragged); }), ragged, {"line 2", "2 values"});
  expectMessage(inputErrorOf([&] { io::openFrames(text); }), text,
                {"not a netCDF, HDF5 or CSV", "line 2", "'this is a letter.'"});
  expectMessage(inputErrorOf([&] { io::openFrames(bad); }), bad, {"m/s", "units"});
}

}  // namespace
}  // namespace liqcrit::test
