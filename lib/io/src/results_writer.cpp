#include "liqcrit/io/results_writer.hpp"

#include <netcdf.h>

#include <cstring>

#include "liqcrit/error.hpp"

namespace liqcrit::io {

namespace {

void putText(int ncid, int var, const char* name, const std::string& value) {
  nc_put_att_text(ncid, var, name, value.size(), value.c_str());
}

int defineVar(int ncid, const char* name, nc_type type, int ndims, const int* dims,
              const char* units, const char* longName) {
  int id = -1;
  if (nc_def_var(ncid, name, type, ndims, dims, &id) != NC_NOERR) return -1;
  if (units) putText(ncid, id, "units", units);
  // Per-frame variables carry the frame time as an auxiliary coordinate (CF), so that xarray
  // and ParaView index them by time.
  if (ndims > 0 && std::strcmp(name, "time") != 0 && std::strcmp(name, "z") != 0 &&
      std::strcmp(name, "y") != 0 && std::strcmp(name, "x") != 0)
    putText(ncid, id, "coordinates", "time");
  if (longName) putText(ncid, id, "long_name", longName);
  if (type == NC_DOUBLE) {
    const double fill = kMissing;
    nc_def_var_fill(ncid, id, 0, &fill);
  } else if (type == NC_INT) {
    const int fill = -1;
    nc_def_var_fill(ncid, id, 0, &fill);
  }
  return id;
}

void writeCoordinate(int ncid, int var, const Axis& a) {
  nc_put_var_double(ncid, var, a.centres.data());
}

}  // namespace

void ResultsWriter::check(int status, const std::string& what) const {
  if (status != NC_NOERR) throw InputError(path_ + ": " + what + ": " + nc_strerror(status));
}

ResultsWriter::ResultsWriter(const std::string& path, const Grid& grid,
                             const ResultsWriterOptions& options)
    : path_(path), grid_(grid), options_(options) {
  check(nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4, &ncid_), "cannot create");
  int dFrame, dZ, dY = -1, dX;
  check(nc_def_dim(ncid_, "frame", NC_UNLIMITED, &dFrame), "define frame");
  check(nc_def_dim(ncid_, "z", grid.nz(), &dZ), "define z");
  if (grid.rank() == 3) check(nc_def_dim(ncid_, "y", grid.ny(), &dY), "define y");
  check(nc_def_dim(ncid_, "x", grid.nx(), &dX), "define x");
  int cz = defineVar(ncid_, "z", NC_DOUBLE, 1, &dZ, "m", "height above the bottom boundary");
  putText(ncid_, cz, "axis", "Z");
  putText(ncid_, cz, "positive", "up");
  int cy = -1;
  if (dY >= 0) {
    cy = defineVar(ncid_, "y", NC_DOUBLE, 1, &dY, "m", "position along the layer (y)");
    putText(ncid_, cy, "axis", "Y");
  }
  int cx = defineVar(ncid_, "x", NC_DOUBLE, 1, &dX, "m", "position along the layer (x)");
  putText(ncid_, cx, "axis", "X");

  vIndex_ =
      defineVar(ncid_, "frame_index", NC_INT, 1, &dFrame, nullptr, "frame index in the input");
  vTime_ = defineVar(ncid_, "time", NC_DOUBLE, 1, &dFrame, "s", "time of the frame");
  vSigma_ = defineVar(ncid_, "sigma_n", NC_DOUBLE, 1, &dFrame, "Pa", "applied normal stress");
  vMean_ = defineVar(ncid_, "layer_mean", NC_DOUBLE, 1, &dFrame, "Pa", "layer mean pore pressure");
  vMax_ = defineVar(ncid_, "p_max", NC_DOUBLE, 1, &dFrame, "Pa", "maximum pore pressure");
  vBest_ = defineVar(ncid_, "planar_best_average", NC_DOUBLE, 1, &dFrame, "Pa",
                     "best horizontal-plane average pore pressure");
  vBestZ_ =
      defineVar(ncid_, "planar_best_z", NC_DOUBLE, 1, &dFrame, "m", "height of the best plane");
  vMargin_ = defineVar(ncid_, "planar_margin", NC_DOUBLE, 1, &dFrame, "1",
                       "(planar_best_average - sigma_n) / sigma_n");
  vLiq_ = defineVar(ncid_, "planar_liquefied", NC_BYTE, 1, &dFrame, nullptr,
                    "1 when the best plane average reaches sigma_n");
  const int dProfile[2] = {dFrame, dZ};
  vProfile_ = defineVar(ncid_, "planar_profile", NC_DOUBLE, 2, dProfile, "Pa",
                        "horizontal-plane average pore pressure <P>_h(z)");
  if (options.withSurface) {
    vSBest_ = defineVar(ncid_, "surface_best_average", NC_DOUBLE, 1, &dFrame, "Pa",
                        "best separating-surface average pore pressure");
    putText(ncid_, vSBest_, "objective", options.surfaceObjective);
    vSMargin_ = defineVar(ncid_, "surface_margin", NC_DOUBLE, 1, &dFrame, "1",
                          "(surface_best_average - sigma_n) / sigma_n");
    vSLiq_ = defineVar(ncid_, "surface_liquefied", NC_BYTE, 1, &dFrame, nullptr,
                       "1 when the best surface average reaches sigma_n");
    vSSlope_ = defineVar(ncid_, "surface_slope", NC_INT, 1, &dFrame, "1",
                         "slope bound K of the surface family (rows per column)");
    std::vector<int> dims{dFrame};
    if (dY >= 0) dims.push_back(dY);
    dims.push_back(dX);
    vSZ_ = defineVar(ncid_, "surface_z", NC_DOUBLE, static_cast<int>(dims.size()), dims.data(), "m",
                     "height of the best separating surface");
    vSRow_ = defineVar(ncid_, "surface_row", NC_INT, static_cast<int>(dims.size()), dims.data(),
                       nullptr, "row index of the best separating surface");
  }
  putText(ncid_, NC_GLOBAL, "Conventions", "CF-1.8");
  putText(ncid_, NC_GLOBAL, "title", "liqcrit analyze results");
  putText(ncid_, NC_GLOBAL, "source_file", options.source);
  putText(ncid_, NC_GLOBAL, "source_variable", options.variable);
  if (!options.history.empty()) putText(ncid_, NC_GLOBAL, "history", options.history);
  check(nc_enddef(ncid_), "end of definitions");
  writeCoordinate(ncid_, cz, grid.z);
  if (cy >= 0) writeCoordinate(ncid_, cy, grid.y);
  writeCoordinate(ncid_, cx, grid.x);
}

ResultsWriter::~ResultsWriter() {
  if (ncid_ >= 0) nc_close(ncid_);
}

void ResultsWriter::close() {
  if (ncid_ >= 0) check(nc_close(ncid_), "close");
  ncid_ = -1;
}

void ResultsWriter::append(const FrameResults& r) {
  const std::size_t at[1] = {records_};
  const auto scalar = [&](int var, double v) {
    check(nc_put_var1_double(ncid_, var, at, &v), "write record");
  };
  const int index = static_cast<int>(r.index);
  check(nc_put_var1_int(ncid_, vIndex_, at, &index), "write frame_index");
  scalar(vTime_, r.time ? *r.time : kMissing);
  scalar(vSigma_, r.sigmaN);
  scalar(vMean_, r.layerMean);
  scalar(vMax_, r.pMax);
  scalar(vBest_, r.planarBest);
  scalar(vBestZ_, r.planarBestZ);
  scalar(vMargin_, r.planarMargin);
  const signed char liq = r.planarLiquefied ? 1 : 0;
  check(nc_put_var1_schar(ncid_, vLiq_, at, &liq), "write planar_liquefied");
  if (r.profile) {
    const std::size_t start[2] = {records_, 0}, count[2] = {1, grid_.nz()};
    check(nc_put_vara_double(ncid_, vProfile_, start, count, r.profile->data()), "write profile");
  }
  if (options_.withSurface) {
    scalar(vSBest_, r.surfaceBest);
    scalar(vSMargin_, r.surfaceMargin);
    const signed char sl = r.surfaceLiquefied ? 1 : 0;
    check(nc_put_var1_schar(ncid_, vSLiq_, at, &sl), "write surface_liquefied");
    check(nc_put_var1_int(ncid_, vSSlope_, at, &r.surfaceSlope), "write surface_slope");
    const std::size_t n = grid_.rowCells();
    std::vector<int> rows(n, -1);
    std::vector<double> z(n, kMissing);
    if (r.surfaceRows && r.surfaceRows->size() == n) {
      for (std::size_t c = 0; c < n; ++c) {
        rows[c] = (*r.surfaceRows)[c];
        if (rows[c] >= 0) z[c] = grid_.z.centres[static_cast<std::size_t>(rows[c])];
      }
    }
    std::size_t start[3] = {records_, 0, 0}, count[3] = {1, grid_.ny(), grid_.nx()};
    if (grid_.rank() == 2) count[1] = grid_.nx();
    check(nc_put_vara_double(ncid_, vSZ_, start, count, z.data()), "write surface_z");
    check(nc_put_vara_int(ncid_, vSRow_, start, count, rows.data()), "write surface_row");
  }
  ++records_;
  check(nc_sync(ncid_), "sync");
}

}  // namespace liqcrit::io
