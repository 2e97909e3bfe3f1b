// The schemas of the files liqcrit writes. Every output file carries the global attributes
//   liqcrit_schema          "run" (simulate), "results" (analyze --out; the JSON too),
//                           "validation", "study"
//   liqcrit_schema_version  an integer, raised when a variable changes meaning or name
// and the readers check them: a file of another schema, or of a newer version than this build
// reads, is refused with a one-line message instead of being misread.
#pragma once

#include <optional>
#include <string>

namespace liqcrit::io {

inline constexpr int kRunSchemaVersion = 1;
inline constexpr int kResultsSchemaVersion = 2;  // 1: the fixed-layout results of liqcrit 0.1

// The version this build writes for `schema` (0 for an unknown name).
int schemaVersion(const std::string& schema);

// For a pressure-map reader: throws InputError when the file says it is a liqcrit file that
// holds no pressure maps (results, validation, study) or one of a newer version than this build.
// Files without the attributes (every file not written by liqcrit) pass.
void checkReadableSchema(const std::string& path, const std::optional<std::string>& schema,
                         const std::optional<double>& version);

}  // namespace liqcrit::io
