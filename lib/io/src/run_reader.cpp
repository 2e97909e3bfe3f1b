#include "liqcrit/io/run_reader.hpp"

#include <netcdf.h>

#include <cmath>
#include <memory>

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

std::optional<CoarseGrain> RunReader::coarseGrain(const std::string& prefix) const {
  const std::optional<std::string> method = textAttribute(prefix);
  if (!method) return std::nullopt;
  if (*method == "none") return CoarseGrain::none();
  if (*method == "model") return CoarseGrain::model();
  const std::optional<double> length = numberAttribute(prefix + "_length");
  if (*method == "length" && length && *length > 0.0 && std::isfinite(*length))
    return CoarseGrain::tent(*length);
  throw InputError(path_ + ": global attribute '" + prefix + "' = '" + shortened(*method) +
                   "' (with " + prefix + "_length): expected none, model, or length with a " +
                   "positive " + prefix + "_length in m");
}

void checkModelDiscretisation(const std::string& path, const std::string& where) {
  const std::string instead = ": give a LENGTH in m instead (a filter for any map)";
  std::unique_ptr<RunReader> run;
  try {
    run = std::make_unique<RunReader>(path);
  } catch (const InputError&) {
    throw InputError(path + ": no global attribute 'fluid_model' (not a netCDF run file): " +
                     where + " needs the discretisation of a liqcrit simulate run" + instead);
  }
  const std::optional<std::string> model = run->textAttribute("fluid_model");
  if (!model)
    throw InputError(path + ": no global attribute 'fluid_model': " + where +
                     " needs the discretisation of a liqcrit simulate run with a grid fluid" +
                     instead);
  if (*model != "grid")
    throw InputError(path + ": fluid_model = '" + *model + "': " + where +
                     " needs a run with a grid fluid (a pressure grid the grains feel)" + instead);
  const std::optional<std::string> scheme = run->textAttribute("fluid_discretisation");
  if (scheme && *scheme != kFluidDiscretisation)
    throw InputError(path + ": fluid_discretisation = '" + *scheme + "' is not one " + where +
                     " knows ('" + kFluidDiscretisation + "')" + instead);
}

}  // namespace liqcrit::io
