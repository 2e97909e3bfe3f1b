// Timing (not a test): reading one frame of a long series costs one frame, not the series.
// Writes a 2000-frame 128 x 128 gzip series to a temporary file, then times
//   A: open + read(1999) only, B: open + read every frame,
// and prints B/A (one run, same machine). Usage: liqcrit_io_bench_frame_read [DIR]
#include <chrono>
#include <filesystem>
#include <iostream>

#include "liqcrit/io/frames.hpp"
#include "map_writer.hpp"

int main(int argc, char** argv) {
  using namespace liqcrit;
  namespace fs = std::filesystem;
  const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path();
  const std::string path = (dir / "liqcrit_bench_frame_read.nc").string();
  const Grid g = Grid::uniform2D(128, 128, 1e-3, 1e-3);
  const std::size_t n = 2000;
  {
    test::MapWriteOptions o;
    o.deflateLevel = 1;
    test::MapSeriesWriter w(path, g, o);
    std::vector<double> v(g.cells());
    for (std::size_t t = 0; t < n; ++t) {
      for (std::size_t c = 0; c < v.size(); ++c)
        v[c] = static_cast<double>(t) + 1e-3 * static_cast<double>(c);
      w.append(FieldView{&g, v.data()}, static_cast<double>(t));
    }
    w.close();
  }
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  {
    auto src = io::openFrames(path);
    if (src->read(n - 1).values[5] != static_cast<double>(n - 1) + 5e-3) return 1;
  }
  const auto t1 = clock::now();
  double sum = 0.0;
  {
    auto src = io::openFrames(path);
    for (std::size_t t = 0; t < n; ++t) sum += src->read(t).values[0];
  }
  const auto t2 = clock::now();
  const double a = std::chrono::duration<double>(t1 - t0).count();
  const double b = std::chrono::duration<double>(t2 - t1).count();
  std::cout << "frames,nz,nx,open_read_last_ms,open_read_all_ms,ratio\n"
            << n << "," << g.nz() << "," << g.nx() << "," << a * 1e3 << "," << b * 1e3 << ","
            << b / a << "\n";
  fs::remove(path);
  return sum > 0.0 ? 0 : 2;
}
