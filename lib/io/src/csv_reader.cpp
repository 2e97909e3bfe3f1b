// CSV reader: one frame, rows are z from the bottom (row 0 of the file is z index 0), columns are
// x. Separators: comma, semicolon, or tabs/spaces. Missing cells: empty, nan, NaN, NA, null.
// An optional first line with a non-numeric field is a header and skipped. Lines starting with
// '#' are comments; "# key: value" (or "key = value") comments may set units, dx, dz, sigma_n
// and periodic. Documented in docs/io.md.
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "liqcrit/error.hpp"
#include "reader_common.hpp"
#include "readers.hpp"

namespace liqcrit::io::detail {
namespace {

bool isMissingToken(const std::string& f) {
  const std::string l = lower(f);
  return l.empty() || l == "nan" || l == "-nan" || l == "na" || l == "n/a" || l == "null" ||
         l == "missing";
}

// Parses a whole field as a number; false when it is not one.
bool parseNumber(const std::string& f, double& v) {
  const char* first = f.data();
  const char* last = f.data() + f.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  return ec == std::errc() && ptr == last;
}

std::vector<std::string> splitFields(const std::string& line, char sep) {
  std::vector<std::string> out;
  if (sep == ' ') {
    std::istringstream ss(line);
    std::string f;
    while (ss >> f) out.push_back(f);
    return out;
  }
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(trim(cur));
  return out;
}

class CsvSource final : public FrameSource {
 public:
  CsvSource(const std::string& path, const ReadOptions& options) {
    path_ = path;
    format_ = "csv";
    variable_ = "csv";
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open");
    std::string line;
    std::optional<std::string> units;
    double dx = 1.0, dz = 1.0;
    std::optional<bool> periodic;
    char sep = 0;
    std::size_t lineNo = 0, firstDataLine = 0;
    bool headerChecked = false;
    std::size_t ncol = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      // A UTF-8 byte-order mark (spreadsheets write one) is not part of the first field.
      if (lineNo == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
      const std::string t = trim(line);
      if (t.empty()) continue;
      if (t[0] == '#') {
        parseComment(t.substr(1), lineNo, units, dx, dz, periodic);
        continue;
      }
      if (sep == 0)
        sep = t.find(',') != std::string::npos ? ',' : t.find(';') != std::string::npos ? ';' : ' ';
      const std::vector<std::string> fields = splitFields(t, sep);
      std::vector<double> row(fields.size());
      std::size_t bad = fields.size(), numeric = 0;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (isMissingToken(fields[i])) {
          row[i] = kMissing;
        } else if (parseNumber(fields[i], row[i])) {
          ++numeric;
          if (!std::isfinite(row[i])) row[i] = kMissing;
        } else if (bad == fields.size()) {
          bad = i;
        }
      }
      if (bad < fields.size()) {
        // The first line may be a header of column names: then none of its fields is a number.
        // A line with some numbers is a data row with a typo, never a header to drop.
        if (!headerChecked && numeric == 0) {
          headerChecked = true;
          continue;
        }
        const std::string field =
            fields[bad].size() > 40 ? fields[bad].substr(0, 40) + "..." : fields[bad];
        throw InputError(path + ": " +
                         (rows_ > 0 || numeric > 0 ? std::string("CSV grid")
                                                   : std::string("not a netCDF, HDF5 or CSV "
                                                                 "pressure grid")) +
                         ": line " + std::to_string(lineNo) + ", field " + std::to_string(bad + 1) +
                         " '" + field + "' is not a number");
      }
      headerChecked = true;
      if (rows_ == 0) {
        ncol = fields.size();
        firstDataLine = lineNo;
      } else if (fields.size() != ncol) {
        throw InputError(path + ": line " + std::to_string(lineNo) + " has " +
                         std::to_string(fields.size()) + " values but line " +
                         std::to_string(firstDataLine) + " has " + std::to_string(ncol) +
                         " (every row of the CSV grid needs the same number of columns)");
      }
      values_.insert(values_.end(), row.begin(), row.end());
      ++rows_;
    }
    if (rows_ == 0) throw InputError(path + ": no rows of numbers (empty grid)");
    double f = 1.0;
    if (options.units)
      f = pressureUnitFactor(*options.units, "--units");
    else if (units)
      f = pressureUnitFactor(*units, path + ": '# units'");
    else
      warnings_.push_back(path +
                          " has no '# units:' line; values read as Pa (give --units to override)");
    pressureUnits_ = options.units.value_or(units.value_or(""));
    unitFactor_ = f;
    for (double& v : values_) v *= f;
    grid_.z = Axis::uniform("z", rows_, dz);
    grid_.x =
        Axis::uniform("x", ncol, dx, 0.0, options.periodic.value_or(periodic.value_or(false)));
    frameCount_ = 1;
  }

  Frame read(std::size_t index) override {
    if (index >= frameCount_)
      throw InputError(path_ + ": frame " + std::to_string(index) +
                       " is out of range (a CSV grid has 1 frame)");
    Frame f;
    f.index = 0;
    if (!sigmaN_.empty()) f.sigmaN = sigmaN_[0];
    f.values = values_;
    return f;
  }

 private:
  void parseComment(const std::string& text, std::size_t lineNo, std::optional<std::string>& units,
                    double& dx, double& dz, std::optional<bool>& periodic) {
    std::size_t colon = text.find(':');
    const std::size_t eq = text.find('=');
    if (colon == std::string::npos || (eq != std::string::npos && eq < colon)) colon = eq;
    if (colon == std::string::npos) return;
    const std::string key = lower(trim(text.substr(0, colon)));
    const std::string value = trim(text.substr(colon + 1));
    const std::string where =
        path_ + ": line " + std::to_string(lineNo) + ": '# " + shortened(key) + "'";
    auto length = [&](double& out) {
      const std::string v = trim(value);
      std::size_t i = 0;
      while (i < v.size() && !std::isspace(static_cast<unsigned char>(v[i]))) ++i;
      double x = 0.0;
      if (!parseNumber(v.substr(0, i), x))
        throw InputError(where + ": '" + shortened(value) + "' is not a positive length");
      // Units first: '5e-324 mm' is a positive number but no positive length in metres.
      x *= lengthUnitFactor(v.substr(i), where);
      if (!(x > 0.0) || !std::isfinite(x))
        throw InputError(where + ": '" + shortened(value) +
                         "' is not a positive finite length in metres");
      out = x;
    };
    if (key == "units") {
      units = value;
    } else if (key == "dx") {
      length(dx);
    } else if (key == "dz") {
      length(dz);
    } else if (key == "sigma_n") {
      sigmaN_ = {parsePressureText(value, where)};
    } else if (key == "periodic") {
      periodic = parseYesNo(value);
      if (!periodic) throw InputError(where + ": '" + shortened(value) + "' is not yes or no");
    } else if (!key.empty() && key.find_first_of(" \t") == std::string::npos) {
      // A one-word key looks like a setting: refuse it rather than ignore it (a mistyped
      // "# unit: kPa" would otherwise read kPa values as Pa). Prose comments have spaces.
      throw InputError(path_ + ": line " + std::to_string(lineNo) + ": unknown header key '" +
                       shortened(key) + "' (known: units, dx, dz, sigma_n, periodic)");
    }
  }

  std::vector<double> values_;
  std::size_t rows_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> openCsv(const std::string& path, const ReadOptions& options) {
  return std::make_unique<CsvSource>(path, options);
}

}  // namespace liqcrit::io::detail
