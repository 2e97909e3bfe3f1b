#include "liqcrit/io/run_reader.hpp"

#include <netcdf.h>

#include "liqcrit/error.hpp"
#include "liqcrit/io/frames.hpp"
#include "reader_common.hpp"
#include "readers.hpp"

namespace liqcrit::io {

RunReader::RunReader(const std::string& path) : path_(path) {
  // The map reader's checks first: a damaged header must not reach libnetcdf's allocator, and
  // a run file must not make validate read other files.
  try {
    detail::checkNetcdfBeforeOpening(path);
  } catch (const InputError& e) {
    throw InputError("run " + std::string(e.what()));
  }
  if (nc_open(path.c_str(), NC_NOWRITE, &ncid_) != NC_NOERR) {
    ncid_ = -1;
    throw InputError("run " + path + ": cannot open (not a netCDF run file?)");
  }
}

RunReader::~RunReader() {
  if (ncid_ >= 0) nc_close(ncid_);
}

bool RunReader::hasVariable(const std::string& name) const {
  int id = -1;
  return nc_inq_varid(ncid_, name.c_str(), &id) == NC_NOERR;
}

std::optional<std::vector<double>> RunReader::series(const std::string& name) const {
  int id = -1;
  if (nc_inq_varid(ncid_, name.c_str(), &id) != NC_NOERR) return std::nullopt;
  int ndims = 0, dim = -1;
  if (nc_inq_varndims(ncid_, id, &ndims) != NC_NOERR || ndims != 1)
    throw InputError("run " + path_ + ": variable " + name + " is not 1D");
  std::size_t n = 0;
  if (nc_inq_vardimid(ncid_, id, &dim) != NC_NOERR || nc_inq_dimlen(ncid_, dim, &n) != NC_NOERR)
    throw InputError("run " + path_ + ": cannot read the dimension of " + name);
  // A netCDF-4 file can declare a sparse record dimension of 2^33 in a few kB.
  if (n > detail::maxFrameCells())
    throw InputError("run " + path_ + ": variable " + shortened(name) + " has " +
                     std::to_string(n) + " values, more than this machine can read (at most " +
                     std::to_string(detail::maxFrameCells()) + "; a damaged header?)");
  std::vector<double> v(n);
  if (n && nc_get_var_double(ncid_, id, v.data()) != NC_NOERR)
    throw InputError("run " + path_ + ": cannot read " + name);
  return v;
}

std::optional<double> RunReader::numberAttribute(const std::string& name) const {
  nc_type t = NC_NAT;
  std::size_t len = 0;
  if (nc_inq_att(ncid_, NC_GLOBAL, name.c_str(), &t, &len) != NC_NOERR || len == 0 ||
      t == NC_CHAR || t == NC_STRING)
    return std::nullopt;
  std::vector<double> v(len);
  if (nc_get_att_double(ncid_, NC_GLOBAL, name.c_str(), v.data()) != NC_NOERR) return std::nullopt;
  return v[0];
}

std::optional<std::string> RunReader::textAttribute(const std::string& name) const {
  nc_type t = NC_NAT;
  std::size_t len = 0;
  if (nc_inq_att(ncid_, NC_GLOBAL, name.c_str(), &t, &len) != NC_NOERR) return std::nullopt;
  if (t == NC_CHAR) {
    std::string s(len, '\0');
    if (len && nc_get_att_text(ncid_, NC_GLOBAL, name.c_str(), s.data()) != NC_NOERR)
      return std::nullopt;
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  if (t == NC_STRING && len == 1) {
    char* p = nullptr;
    if (nc_get_att_string(ncid_, NC_GLOBAL, name.c_str(), &p) != NC_NOERR) return std::nullopt;
    std::string s = p ? p : "";
    nc_free_string(1, &p);
    return s;
  }
  return std::nullopt;
}

std::optional<std::string> RunReader::schema() const {
  return textAttribute("liqcrit_schema");
}

std::optional<double> RunReader::sigmaN() const {
  const std::optional<double> number = numberAttribute("sigma_n");
  const std::optional<std::string> text = number ? std::nullopt : textAttribute("sigma_n");
  if (!number && !text) return std::nullopt;
  return sigmaNFromAttributes(number, text, textAttribute("sigma_n_units").value_or(""),
                              path_ + ": global attribute 'sigma_n'");
}

}  // namespace liqcrit::io
