// RunWriter on the netCDF-C API (netCDF-4/HDF5 storage, CF attributes).
#include "liqcrit/io/run_writer.hpp"

#include <netcdf.h>

#include <cmath>
#include <limits>

#include "liqcrit/error.hpp"
#include "liqcrit/io/schema.hpp"

namespace liqcrit::io {

namespace {

nc_type ncType(VarType t) {
  switch (t) {
    case VarType::kDouble:
      return NC_DOUBLE;
    case VarType::kFloat:
      return NC_FLOAT;
    case VarType::kInt:
      return NC_INT;
    case VarType::kString:
      return NC_STRING;
    case VarType::kByte:
      return NC_BYTE;
  }
  return NC_DOUBLE;
}

}  // namespace

RunWriter::RunWriter(const std::string& path, const std::string& schema) : path_(path) {
  check(nc_create(path.c_str(), NC_CLOBBER | NC_NETCDF4, &ncid_), "cannot create");
  check(nc_put_att_text(ncid_, NC_GLOBAL, "Conventions", 6, "CF-1.8"), "Conventions");
  setAttribute("liqcrit_schema", schema);
  setAttribute("liqcrit_schema_version", static_cast<long long>(schemaVersion(schema)));
  // "no" until close() completes: a killed or failed writer leaves that mark in the file.
  setAttribute("liqcrit_complete", std::string("no"));
}

RunWriter::~RunWriter() {
  if (ncid_ >= 0) nc_close(ncid_);
}

void RunWriter::check(int status, const std::string& what) const {
  if (status != NC_NOERR)
    throw InputError("netCDF " + path_ + ": " + what + ": " + nc_strerror(status));
}

void RunWriter::defineMode(bool on) {
  if (on == defining_) return;
  check(on ? nc_redef(ncid_) : nc_enddef(ncid_), on ? "redef" : "enddef");
  defining_ = on;
}

int RunWriter::varId(const std::string& var) const {
  int id = -1;
  check(nc_inq_varid(ncid_, var.c_str(), &id), "variable " + var);
  return id;
}

void RunWriter::addDimension(const std::string& name, std::size_t length) {
  defineMode(true);
  int id;
  check(nc_def_dim(ncid_, name.c_str(), length == 0 ? NC_UNLIMITED : length, &id),
        "dimension " + name);
}

void RunWriter::addVariable(const VariableSpec& spec) {
  defineMode(true);
  std::vector<int> dims;
  for (const std::string& d : spec.dims) {
    int id;
    check(nc_inq_dimid(ncid_, d.c_str(), &id), "variable " + spec.name + ": dimension " + d);
    dims.push_back(id);
  }
  int id;
  check(nc_def_var(ncid_, spec.name.c_str(), ncType(spec.type), static_cast<int>(dims.size()),
                   dims.data(), &id),
        "variable " + spec.name);
  auto text = [&](const char* name, const std::string& v) {
    if (!v.empty())
      check(nc_put_att_text(ncid_, id, name, v.size(), v.c_str()), spec.name + ":" + name);
  };
  text("units", spec.units);
  text("long_name", spec.longName);
  text("standard_name", spec.standardName);
  for (const auto& [k, v] : spec.attributes) text(k.c_str(), v);
  if (spec.fill && spec.type == VarType::kDouble) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    check(nc_def_var_fill(ncid_, id, 0, &nan), spec.name + ":_FillValue");
  } else if (spec.fill && spec.type == VarType::kFloat) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    check(nc_def_var_fill(ncid_, id, 0, &nan), spec.name + ":_FillValue");
  } else if (spec.fill && spec.integerFill &&
             (spec.type == VarType::kInt || spec.type == VarType::kByte)) {
    if (spec.type == VarType::kInt) {
      const int v = static_cast<int>(*spec.integerFill);
      check(nc_def_var_fill(ncid_, id, 0, &v), spec.name + ":_FillValue");
    } else {
      const signed char v = static_cast<signed char>(*spec.integerFill);
      check(nc_def_var_fill(ncid_, id, 0, &v), spec.name + ":_FillValue");
    }
  }
}

void RunWriter::setAttribute(const std::string& name, const std::string& value) {
  defineMode(true);
  check(nc_put_att_text(ncid_, NC_GLOBAL, name.c_str(), value.size(), value.c_str()), name);
}
void RunWriter::setAttribute(const std::string& name, double value) {
  defineMode(true);
  check(nc_put_att_double(ncid_, NC_GLOBAL, name.c_str(), NC_DOUBLE, 1, &value), name);
}
void RunWriter::setAttribute(const std::string& name, long long value) {
  defineMode(true);
  check(nc_put_att_longlong(ncid_, NC_GLOBAL, name.c_str(), NC_INT64, 1, &value), name);
}
void RunWriter::setVariableAttribute(const std::string& var, const std::string& name,
                                     const std::string& value) {
  defineMode(true);
  check(nc_put_att_text(ncid_, varId(var), name.c_str(), value.size(), value.c_str()),
        var + ":" + name);
}
void RunWriter::setVariableAttribute(const std::string& var, const std::string& name,
                                     double value) {
  defineMode(true);
  check(nc_put_att_double(ncid_, varId(var), name.c_str(), NC_DOUBLE, 1, &value), var + ":" + name);
}

void RunWriter::setVariableAttribute(const std::string& var, const std::string& name,
                                     std::span<const int> values) {
  defineMode(true);
  const int id = varId(var);
  nc_type type = NC_INT;
  check(nc_inq_vartype(ncid_, id, &type), var);
  check(nc_put_att_int(ncid_, id, name.c_str(), type, values.size(), values.data()),
        var + ":" + name);
}

std::vector<std::size_t> RunWriter::dimensionLengths(int id, const std::string& var) const {
  int ndims = 0;
  check(nc_inq_varndims(ncid_, id, &ndims), var);
  std::vector<int> dims(static_cast<std::size_t>(ndims));
  check(nc_inq_vardimid(ncid_, id, dims.data()), var);
  std::vector<std::size_t> lengths(dims.size());
  for (std::size_t k = 0; k < dims.size(); ++k)
    check(nc_inq_dimlen(ncid_, dims[k], &lengths[k]), var);
  return lengths;
}

void RunWriter::write(const std::string& var, std::span<const double> values) {
  defineMode(false);
  const int id = varId(var);
  std::size_t total = 1;
  for (std::size_t len : dimensionLengths(id, var)) total *= len;
  if (values.size() != total)
    throw InputError("netCDF " + path_ + ": variable " + var + ": " +
                     std::to_string(values.size()) + " values for " + std::to_string(total));
  check(nc_put_var_double(ncid_, id, values.data()), "writing " + var);
}

void RunWriter::writeRecord(const std::string& var, std::size_t record,
                            std::span<const double> values) {
  defineMode(false);
  auto found = recordShapes_.find(var);
  if (found == recordShapes_.end()) {
    RecordShape shape;
    shape.id = varId(var);
    shape.count = dimensionLengths(shape.id, var);
    if (shape.count.empty())
      throw InputError("netCDF " + path_ + ": variable " + var + " has no record dim");
    shape.count[0] = 1;
    shape.start.assign(shape.count.size(), 0);
    for (std::size_t k = 1; k < shape.count.size(); ++k) shape.values *= shape.count[k];
    found = recordShapes_.emplace(var, std::move(shape)).first;
  }
  RecordShape& shape = found->second;
  if (values.size() != shape.values)
    throw InputError("netCDF " + path_ + ": variable " + var + ": record of " +
                     std::to_string(values.size()) + " values for " + std::to_string(shape.values));
  shape.start[0] = record;
  const int status =
      nc_put_vara_double(ncid_, shape.id, shape.start.data(), shape.count.data(), values.data());
  if (status != NC_NOERR) check(status, "writing " + var);
}

void RunWriter::writeText(const std::string& var, std::size_t index, const std::string& text) {
  defineMode(false);
  const int id = varId(var);
  const std::size_t start[1] = {index}, count[1] = {1};
  const char* value = text.c_str();
  check(nc_put_vara_string(ncid_, id, start, count, &value), "writing " + var);
}

void RunWriter::sync() {
  defineMode(false);
  check(nc_sync(ncid_), "sync");
}

void RunWriter::close() {
  if (ncid_ < 0) return;
  setAttribute("liqcrit_complete", std::string("yes"));
  const int status = nc_close(ncid_);
  ncid_ = -1;
  check(status, "close");
}

bool RunWriter::hasVariable(const std::string& var) const {
  int id = -1;
  return nc_inq_varid(ncid_, var.c_str(), &id) == NC_NOERR;
}

void copyRunData(const std::string& from, RunWriter& to, std::size_t seriesRecords,
                 std::size_t frameRecords) {
  int ncid = -1;
  if (nc_open(from.c_str(), NC_NOWRITE, &ncid) != NC_NOERR)
    throw InputError("run " + from + ": cannot open to continue it");
  int nvars = 0;
  nc_inq_nvars(ncid, &nvars);
  try {
    for (int id = 0; id < nvars; ++id) {
      char name[NC_MAX_NAME + 1];
      int ndims = 0, dims[NC_MAX_VAR_DIMS];
      nc_type type = NC_NAT;
      nc_inq_var(ncid, id, name, &type, &ndims, dims, nullptr);
      if (type == NC_STRING || type == NC_CHAR || !to.hasVariable(name)) continue;
      std::vector<std::size_t> len(static_cast<std::size_t>(ndims));
      std::string first;
      for (int d = 0; d < ndims; ++d) {
        char dn[NC_MAX_NAME + 1];
        nc_inq_dim(ncid, dims[d], dn, &len[static_cast<std::size_t>(d)]);
        if (d == 0) first = dn;
      }
      std::size_t inner = 1;
      for (int d = 1; d < ndims; ++d) inner *= len[static_cast<std::size_t>(d)];
      const bool records = ndims > 0 && (first == "time" || first == "frame");
      if (!records) {
        std::vector<double> v(inner * (ndims ? len[0] : 1));
        if (nc_get_var_double(ncid, id, v.data()) != NC_NOERR)
          throw InputError("run " + from + ": cannot read " + name);
        to.write(name, v);
        continue;
      }
      const std::size_t want = first == "time" ? seriesRecords : frameRecords;
      if (len[0] < want)
        throw InputError("run " + from + ": " + name + " has " + std::to_string(len[0]) +
                         " records, the checkpoint expects " + std::to_string(want));
      std::vector<std::size_t> start(len.size(), 0), count = len;
      count[0] = 1;
      std::vector<double> v(inner);
      for (std::size_t r = 0; r < want; ++r) {
        start[0] = r;
        if (nc_get_vara_double(ncid, id, start.data(), count.data(), v.data()) != NC_NOERR)
          throw InputError("run " + from + ": cannot read " + name);
        to.writeRecord(name, r, v);
      }
    }
  } catch (...) {
    nc_close(ncid);
    throw;
  }
  nc_close(ncid);
}

}  // namespace liqcrit::io
