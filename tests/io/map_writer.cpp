// CF netCDF-4 writer for pressure-map series (layout documented in map_writer.hpp).
#include "map_writer.hpp"

#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"

namespace liqcrit::test {
namespace {

constexpr short kShortFill = NC_FILL_SHORT;  // -32767; packed values use -32766..32767
constexpr double kShortLow = -32766.0, kShortHigh = 32767.0;

void putText(int ncid, int varid, const char* name, const std::string& value, int& status) {
  if (status == NC_NOERR) status = nc_put_att_text(ncid, varid, name, value.size(), value.c_str());
}

void putDouble(int ncid, int varid, const char* name, double value, int& status) {
  if (status == NC_NOERR) status = nc_put_att_double(ncid, varid, name, NC_DOUBLE, 1, &value);
}

std::vector<std::string> gridProblems(const Grid& grid) {
  std::vector<std::string> p;
  auto axis = [&](const Axis& a, const char* role, bool required) {
    if (a.size() == 0) {
      if (required) p.push_back(std::string("grid axis ") + role + " is empty");
      return;
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!std::isfinite(a.centres[i]) || (i > 0 && !(a.centres[i] > a.centres[i - 1]))) {
        p.push_back(std::string("grid axis ") + role +
                    " centres are not finite and strictly "
                    "increasing at index " +
                    std::to_string(i));
        return;
      }
    }
  };
  axis(grid.z, "z", true);
  axis(grid.y, "y", false);
  axis(grid.x, "x", true);
  return p;
}

}  // namespace

std::vector<std::string> MapWriteOptions::validate() const {
  std::vector<std::string> p;
  if (variable.empty()) p.push_back("variable name is empty");
  for (const char* reserved : {"x", "y", "z", "sigma_n"}) {
    if (variable == reserved) p.push_back("variable name '" + variable + "' is a coordinate name");
  }
  if (timeName.empty()) p.push_back("time dimension name is empty");
  if (timeName == variable || timeName == "x" || timeName == "y" || timeName == "z")
    p.push_back("time dimension name '" + timeName + "' clashes with another name");
  try {
    io::pressureUnitFactor(units, "units");
  } catch (const InputError& e) {
    p.push_back(e.what());
  }
  if (deflateLevel < 0 || deflateLevel > 9)
    p.push_back("deflateLevel " + std::to_string(deflateLevel) + " is not in 0..9");
  if (sigmaN && !(std::isfinite(*sigmaN) && *sigmaN > 0.0))
    p.push_back("sigmaN " + std::to_string(*sigmaN) + " is not a positive pressure");
  if (packRange && !(std::isfinite(packRange->first) && std::isfinite(packRange->second) &&
                     packRange->first <= packRange->second))
    p.push_back("packRange is not a finite range (low <= high)");
  return p;
}

MapSeriesWriter::MapSeriesWriter(std::string path, const Grid& grid, MapWriteOptions options)
    : path_(std::move(path)), grid_(grid), options_(std::move(options)) {
  std::vector<std::string> problems = options_.validate();
  for (auto& g : gridProblems(grid_)) problems.push_back(std::move(g));
  if (options_.storage == MapStorage::kInt16 && !options_.packRange)
    problems.push_back("Int16 storage needs packRange");
  if (!problems.empty()) {
    std::string m = path_ + ": cannot write the map series:";
    for (std::size_t i = 0; i < problems.size(); ++i) m += (i ? "; " : " ") + problems[i];
    throw InputError(m);
  }
  unitFactor_ = io::pressureUnitFactor(options_.units, "units");
  if (options_.storage == MapStorage::kInt16) {
    // Pack in written units: v = stored * scale + offset covers the range with 65533 levels.
    const double lo = options_.packRange->first / unitFactor_;
    const double hi = options_.packRange->second / unitFactor_;
    scale_ = hi > lo ? (hi - lo) / (kShortHigh - kShortLow) : 1.0;
    offset_ = lo - kShortLow * scale_;
  }

  int ncid = -1;
  check(nc_create(path_.c_str(), NC_CLOBBER | NC_NETCDF4, &ncid), "cannot create the file");
  ncid_ = ncid;
  int st = NC_NOERR;
  const bool is3D = grid_.rank() == 3;
  int dz = -1, dy = -1, dx = -1;
  check(nc_def_dim(ncid_, options_.timeName.c_str(), NC_UNLIMITED, &timeDim_), "time dimension");
  check(nc_def_dim(ncid_, "z", grid_.nz(), &dz), "dimension z");
  if (is3D) check(nc_def_dim(ncid_, "y", grid_.y.size(), &dy), "dimension y");
  check(nc_def_dim(ncid_, "x", grid_.nx(), &dx), "dimension x");

  auto coord = [&](const char* name, int dim, const char* axis, const char* longName,
                   const Axis* periodicAxis) {
    int v = -1;
    check(nc_def_var(ncid_, name, NC_DOUBLE, 1, &dim, &v), std::string("variable ") + name);
    putText(ncid_, v, "units", "m", st);
    putText(ncid_, v, "long_name", longName, st);
    putText(ncid_, v, "axis", axis, st);
    if (periodicAxis) putText(ncid_, v, "periodic", periodicAxis->periodic ? "true" : "false", st);
    if (!periodicAxis) putText(ncid_, v, "positive", "up", st);
    return v;
  };
  const int vz = coord("z", dz, "Z", "height across the layer, from the bottom boundary", nullptr);
  const int vy = is3D ? coord("y", dy, "Y", "position along the layer (y)", &grid_.y) : -1;
  const int vx = coord("x", dx, "X", "position along the layer (x)", &grid_.x);

  std::vector<int> dims = {timeDim_, dz};
  if (is3D) dims.push_back(dy);
  dims.push_back(dx);
  const nc_type type = options_.storage == MapStorage::kFloat64   ? NC_DOUBLE
                       : options_.storage == MapStorage::kFloat32 ? NC_FLOAT
                                                                  : NC_SHORT;
  check(nc_def_var(ncid_, options_.variable.c_str(), type, static_cast<int>(dims.size()),
                   dims.data(), &varid_),
        "variable '" + options_.variable + "'");
  std::vector<std::size_t> chunk = {1, grid_.nz()};
  if (is3D) chunk.push_back(grid_.y.size());
  chunk.push_back(grid_.nx());
  check(nc_def_var_chunking(ncid_, varid_, NC_CHUNKED, chunk.data()), "chunking");
  if (options_.deflateLevel > 0)
    check(nc_def_var_deflate(ncid_, varid_, 1, 1, options_.deflateLevel), "compression");
  if (type == NC_DOUBLE) {
    const double fill = NC_FILL_DOUBLE;
    check(nc_def_var_fill(ncid_, varid_, 0, &fill), "_FillValue");
  } else if (type == NC_FLOAT) {
    const float fill = NC_FILL_FLOAT;
    check(nc_def_var_fill(ncid_, varid_, 0, &fill), "_FillValue");
  } else {
    check(nc_def_var_fill(ncid_, varid_, 0, &kShortFill), "_FillValue");
    putDouble(ncid_, varid_, "scale_factor", scale_, st);
    putDouble(ncid_, varid_, "add_offset", offset_, st);
  }
  putText(ncid_, varid_, "units", options_.units, st);
  putText(ncid_, varid_, "long_name", options_.longName, st);

  putText(ncid_, NC_GLOBAL, "Conventions", "CF-1.8", st);
  putText(ncid_, NC_GLOBAL, "source", "liqcrit", st);
  if (!options_.title.empty()) putText(ncid_, NC_GLOBAL, "title", options_.title, st);
  if (options_.sigmaN) {
    putDouble(ncid_, NC_GLOBAL, "sigma_n", *options_.sigmaN, st);
    putText(ncid_, NC_GLOBAL, "sigma_n_units", "Pa", st);
  }
  for (const auto& [k, v] : options_.attributes) putText(ncid_, NC_GLOBAL, k.c_str(), v, st);
  check(st, "attributes");
  check(nc_enddef(ncid_), "header");
  check(nc_put_var_double(ncid_, vz, grid_.z.centres.data()), "coordinate z");
  if (is3D) check(nc_put_var_double(ncid_, vy, grid_.y.centres.data()), "coordinate y");
  check(nc_put_var_double(ncid_, vx, grid_.x.centres.data()), "coordinate x");
}

MapSeriesWriter::~MapSeriesWriter() {
  if (ncid_ >= 0) nc_close(ncid_);
}

void MapSeriesWriter::check(int status, const std::string& what) const {
  if (status != NC_NOERR)
    throw InputError(path_ + ": cannot write " + what + ": " + nc_strerror(status));
}

// The time coordinate and the sigma_n variable appear with the first frame that has one;
// earlier frames read back as _FillValue there (netCDF-4 allows redefinition at any time).
void MapSeriesWriter::ensureTimeVar() {
  if (timeVar_ >= 0) return;
  check(nc_redef(ncid_), "header");
  check(nc_def_var(ncid_, options_.timeName.c_str(), NC_DOUBLE, 1, &timeDim_, &timeVar_),
        "time coordinate");
  const double fill = NC_FILL_DOUBLE;
  check(nc_def_var_fill(ncid_, timeVar_, 0, &fill), "time _FillValue");
  int st = NC_NOERR;
  putText(ncid_, timeVar_, "units", "s", st);
  putText(ncid_, timeVar_, "standard_name", "time", st);
  putText(ncid_, timeVar_, "long_name", "time", st);
  putText(ncid_, timeVar_, "axis", "T", st);
  check(st, "time attributes");
  check(nc_enddef(ncid_), "header");
}

void MapSeriesWriter::ensureSigmaVar() {
  if (sigmaVar_ >= 0) return;
  check(nc_redef(ncid_), "header");
  check(nc_def_var(ncid_, "sigma_n", NC_DOUBLE, 1, &timeDim_, &sigmaVar_), "variable sigma_n");
  const double fill = NC_FILL_DOUBLE;
  check(nc_def_var_fill(ncid_, sigmaVar_, 0, &fill), "sigma_n _FillValue");
  int st = NC_NOERR;
  putText(ncid_, sigmaVar_, "units", "Pa", st);
  putText(ncid_, sigmaVar_, "long_name", "applied normal stress", st);
  check(st, "sigma_n attributes");
  check(nc_enddef(ncid_), "header");
  // Frames written before this one carry the global value, if any.
  if (options_.sigmaN) {
    for (std::size_t k = 0; k < written_; ++k)
      check(nc_put_var1_double(ncid_, sigmaVar_, &k, &*options_.sigmaN), "sigma_n");
  }
}

void MapSeriesWriter::append(const FieldView& frame, std::optional<double> time,
                             std::optional<double> sigmaN) {
  if (ncid_ < 0) throw InputError(path_ + ": cannot append a frame after close()");
  if (!frame.grid || frame.size() != grid_.cells())
    throw InputError(path_ + ": frame " + std::to_string(written_) + " has " +
                     std::to_string(frame.grid ? frame.size() : 0) + " cells; the grid has " +
                     std::to_string(grid_.cells()));
  const std::size_t k = written_;
  std::vector<std::size_t> start = {k, 0, 0}, count = {1, grid_.nz()};
  if (grid_.rank() == 3) {
    start.push_back(0);
    count.push_back(grid_.y.size());
  }
  count.push_back(grid_.nx());
  const std::size_t n = grid_.cells();
  if (options_.storage == MapStorage::kInt16) {
    std::vector<short> packed(n);
    for (std::size_t c = 0; c < n; ++c) {
      const double v = frame.values[c];
      if (isMissing(v)) {
        packed[c] = kShortFill;
        continue;
      }
      const double s = std::round((v / unitFactor_ - offset_) / scale_);
      packed[c] = static_cast<short>(std::clamp(s, kShortLow, kShortHigh));
    }
    check(nc_put_vara_short(ncid_, varid_, start.data(), count.data(), packed.data()),
          "frame " + std::to_string(k));
  } else {
    const double fill = options_.storage == MapStorage::kFloat32
                            ? static_cast<double>(NC_FILL_FLOAT)
                            : NC_FILL_DOUBLE;
    std::vector<double> out(n);
    for (std::size_t c = 0; c < n; ++c) {
      const double v = frame.values[c];
      out[c] = isMissing(v) ? fill : v / unitFactor_;
    }
    check(nc_put_vara_double(ncid_, varid_, start.data(), count.data(), out.data()),
          "frame " + std::to_string(k));
  }
  if (time) {
    ensureTimeVar();
    check(nc_put_var1_double(ncid_, timeVar_, &start[0], &*time), "time");
  }
  if (sigmaN || sigmaVar_ >= 0) {
    ensureSigmaVar();
    const std::optional<double> value = sigmaN ? sigmaN : options_.sigmaN;
    if (value) check(nc_put_var1_double(ncid_, sigmaVar_, &start[0], &*value), "sigma_n");
  }
  ++written_;
}

void MapSeriesWriter::append(const Frame& frame) {
  if (frame.values.size() != grid_.cells())
    throw InputError(path_ + ": frame " + std::to_string(written_) + " has " +
                     std::to_string(frame.values.size()) + " values; the grid has " +
                     std::to_string(grid_.cells()));
  append(frame.view(grid_), frame.time, frame.sigmaN);
}

void MapSeriesWriter::close() {
  if (ncid_ < 0) return;
  const int id = ncid_;
  ncid_ = -1;
  check(nc_close(id), "the file (close)");
}

void writeMapSeriesNetcdf(const std::string& path, const Grid& grid,
                          const std::vector<Frame>& frames, const MapWriteOptions& options) {
  MapWriteOptions o = options;
  if (o.storage == MapStorage::kInt16 && !o.packRange) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Frame& f : frames) {
      for (double v : f.values) {
        if (isMissing(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    o.packRange = lo <= hi ? std::pair(lo, hi) : std::pair(0.0, 0.0);
  }
  MapSeriesWriter w(path, grid, std::move(o));
  for (const Frame& f : frames) w.append(f);
  w.close();
}

}  // namespace liqcrit::test
