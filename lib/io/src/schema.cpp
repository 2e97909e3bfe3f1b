#include "liqcrit/io/schema.hpp"

#include <cmath>

#include "liqcrit/error.hpp"

namespace liqcrit::io {

int schemaVersion(const std::string& schema) {
  if (schema == "run") return kRunSchemaVersion;
  if (schema == "results") return kResultsSchemaVersion;
  if (schema == "validation" || schema == "study") return 1;
  return 0;
}

void checkReadableSchema(const std::string& path, const std::optional<std::string>& schema,
                         const std::optional<double>& version) {
  if (!schema) return;
  if (*schema != "run") {
    const std::string what = schemaVersion(*schema) > 0 ? "a liqcrit " + *schema + " file"
                                                        : "liqcrit_schema '" + *schema + "'";
    throw InputError(
        path + ": " + what +
        " holds no pressure maps (analyze reads run files, netCDF, HDF5 and CSV maps)");
  }
  if (version && (!std::isfinite(*version) || *version > kRunSchemaVersion))
    throw InputError(path + ": liqcrit_schema_version " +
                     (std::isfinite(*version) ? std::to_string(static_cast<long long>(*version))
                                              : std::string("nan")) +
                     " of a run file is newer than this build reads (" +
                     std::to_string(kRunSchemaVersion) + "): update liqcrit");
}

}  // namespace liqcrit::io
