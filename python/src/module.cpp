// _liqcrit: the criterion library for Python (pybind11). The package liqcrit (python/liqcrit)
// wraps it into numpy and xarray objects; this file only moves arrays in and records out.
//
//   _analyze(values, z, y, x, periodic_x, periodic_y, sigma_n, tolerance, criteria, slope,
//            slope_y, max_angle, mask, decide) -> dict: names, specs, records
//   _read(path, variable, dims, periodic, units, begin, end) -> dict: values, axes, times, ...
//   _zero_copy(array) -> bool: whether _analyze reads `array` in place
//   _require_real(array, where): TypeError naming the dtype unless it is integer or floating
//   _cpp_seconds_per_call(values2d, z, x, repeats, criteria) -> float: the C++ loop alone
//   _sigma_n_from_attrs, _periodic_from_attr, _file_metadata: sigma_n and periodicity as the
//            file readers resolve them (one place for every input path)
//   _plausibility(values, sigma_n, index, units, unit_factor, where) -> analyze's warnings
//   _coarse_grain_check(text, path) -> dict: method, length, description (model: checked
//            against the run file at `path`); _coarse_grain_apply(values, z, text) -> the
//            frames filtered in z (liqcrit/coarse_grain.hpp)
//
// Float64 C-contiguous input is read in place (no copy); other dtypes and layouts are converted
// once; complex, datetime, string, object and boolean arrays are refused with a TypeError naming
// the dtype. The GIL is released while the criteria run. liqcrit::InputError becomes ValueError
// with the command line's one-line message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "liqcrit/analysis/plausibility.hpp"
#include "liqcrit/coarse_grain.hpp"
#include "liqcrit/criteria.hpp"
#include "liqcrit/error.hpp"
#include "liqcrit/io/axes.hpp"
#include "liqcrit/io/frames.hpp"
#include "liqcrit/io/results_writer.hpp"
#include "liqcrit/io/run_reader.hpp"
#include "liqcrit/io/schema.hpp"
#include "liqcrit/validation/report.hpp"
#include "liqcrit/validation/validation.hpp"

namespace py = pybind11;
using namespace liqcrit;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Pressures are real numbers. Array's forcecast would take complex values (dropping the
// imaginary part), datetimes and timedeltas (as their integer counts), strings ("1.5") and
// object or boolean arrays without a word: only integer and floating dtypes are pressures.
void requireRealNumbers(const py::object& obj, const std::string& where) {
  const py::array a = py::array::ensure(obj);
  if (!a) throw py::type_error(where + ": expected an array of numbers");
  const char kind = a.dtype().kind();
  if (kind == 'i' || kind == 'u' || kind == 'f') return;
  throw py::type_error(where + ": dtype " + py::str(a.dtype()).cast<std::string>() +
                       " is not a pressure; pressures must be integer or floating-point "
                       "numbers (convert with .astype(float), or take .real of a complex "
                       "array)");
}

Axis makeAxis(const char* name, const Array& c, bool periodic) {
  Axis a;
  a.name = name;
  a.periodic = periodic;
  a.centres.assign(c.data(), c.data() + c.size());
  return a;
}

const char* shapeName(FieldShape s) {
  switch (s) {
    case FieldShape::kScalar:
      return "scalar";
    case FieldShape::kRows:
      return "rows";
    case FieldShape::kColumns:
      return "columns";
    case FieldShape::kIntervals:
      return "intervals";
  }
  return "scalar";
}
const char* kindName(FieldKind k) {
  switch (k) {
    case FieldKind::kReal:
      return "real";
    case FieldKind::kInteger:
      return "integer";
    case FieldKind::kFlag:
      return "flag";
    case FieldKind::kCategory:
      return "category";
  }
  return "real";
}

py::dict specDict(const FieldSpec& f) {
  py::dict d;
  d["name"] = f.name;
  d["shape"] = shapeName(f.shape);
  d["kind"] = kindName(f.kind);
  d["units"] = f.units;
  d["long_name"] = f.longName;
  d["categories"] = f.categories;
  d["rank"] = f.rank;
  return d;
}

std::vector<py::ssize_t> fieldShape(FieldShape s, std::size_t frames, const Grid& g) {
  const auto n = static_cast<py::ssize_t>(frames);
  switch (s) {
    case FieldShape::kScalar:
      return {n};
    case FieldShape::kRows:
      return {n, static_cast<py::ssize_t>(g.nz())};
    case FieldShape::kColumns:
      if (g.rank() == 3)
        return {n, static_cast<py::ssize_t>(g.ny()), static_cast<py::ssize_t>(g.nx())};
      return {n, static_cast<py::ssize_t>(g.nx())};
    case FieldShape::kIntervals:
      return {n, static_cast<py::ssize_t>(intervalSlots(g)), 2};
  }
  return {n};
}

SurfaceOptions surfaceOptions(int slope, std::optional<int> slopeY, std::optional<double> maxAngle,
                              const std::string& mask) {
  SurfaceOptions so;
  so.slope = slope;
  so.slopeY = slopeY;
  so.maxAngleDeg = maxAngle;
  if (mask == "impassable") {
    so.mask = MaskPolicy::kImpassable;
  } else if (mask == "row-mean") {
    so.mask = MaskPolicy::kFillRowMean;
  } else if (mask.rfind("fill:", 0) == 0) {
    so.mask = MaskPolicy::kFillValue;
    try {
      so.fillValue = std::stod(mask.substr(5));
    } catch (const std::exception&) {
      throw InputError("mask '" + shortened(mask) + "': expected fill:VALUE with VALUE in Pa");
    }
  } else {
    throw InputError("mask '" + shortened(mask) + "': expected impassable, row-mean or fill:VALUE");
  }
  so.validate();
  return so;
}

// The results schema (the one `analyze --out` writes), for the xarray Dataset.
py::list resultsSchema(const Grid& grid, const std::vector<std::unique_ptr<Criterion>>& criteria,
                       const std::vector<std::string>& names) {
  std::vector<const Criterion*> pointers;
  for (const auto& c : criteria) pointers.push_back(c.get());
  py::list variables;
  static const char* kParts[] = {"best_average", "margin", "effective_stress", "liquefied"};
  for (const io::ResultsVariable& v : io::resultsVariables(grid, pointers)) {
    py::dict d;
    d["name"] = v.spec.name;
    d["dims"] = v.spec.dims;
    d["units"] = v.spec.units;
    d["long_name"] = v.spec.longName;
    py::dict attrs;
    for (const auto& [k, value] : v.spec.attributes) attrs[py::str(k)] = value;
    d["attributes"] = attrs;
    d["flag_values"] = v.flagValues;
    d["criterion"] = names[v.criterion];
    d["part"] = v.field >= 0
                    ? criteria[v.criterion]->fields()[static_cast<std::size_t>(v.field)].name
                    : std::string(kParts[-v.field - 1]);
    d["is_field"] = v.field >= 0;
    d["type"] = v.spec.type == io::VarType::kInt    ? "int32"
                : v.spec.type == io::VarType::kByte ? "int8"
                                                    : "float64";
    variables.append(d);
  }
  return variables;
}

py::dict analyze(py::object valuesObj, Array z, std::optional<Array> y, Array x, bool periodicX,
                 bool periodicY, Array sigmaN, double tolerance, const std::string& criteriaList,
                 int slope, std::optional<int> slopeY, std::optional<double> maxAngle,
                 const std::string& mask, bool decideMode) {
  requireRealNumbers(valuesObj, "values");
  const Array values = Array::ensure(valuesObj);
  if (!values) throw InputError("values: expected an array of numbers");
  Grid grid;
  grid.z = makeAxis("z", z, false);
  grid.x = makeAxis("x", x, periodicX);
  if (y) grid.y = makeAxis("y", *y, periodicY);
  const int rank = grid.rank();
  if (values.ndim() != rank + 1)
    throw InputError("values: expected " + std::to_string(rank + 1) + " dimensions (frame, z, " +
                     (rank == 3 ? "y, " : "") + "x), got " + std::to_string(values.ndim()));
  const auto frames = static_cast<std::size_t>(values.shape(0));
  if (static_cast<std::size_t>(values.shape(1)) != grid.nz() ||
      static_cast<std::size_t>(values.shape(values.ndim() - 1)) != grid.nx() ||
      (rank == 3 && static_cast<std::size_t>(values.shape(2)) != grid.ny()))
    throw InputError("values: the shape does not match the coordinates");
  if (static_cast<std::size_t>(sigmaN.size()) != frames)
    throw InputError("sigma_n: expected one value per frame");
  if (!(tolerance >= 0.0 && tolerance < 1.0))
    throw InputError("tolerance " + std::to_string(tolerance) + ": must be in [0, 1)");
  for (std::size_t k = 0; k < frames; ++k)
    if (!(sigmaN.data()[k] > 0.0) || !std::isfinite(sigmaN.data()[k]))
      throw InputError("sigma_n = " + std::to_string(sigmaN.data()[k]) +
                       " Pa: sigma_n must be a positive number of pascals");
  CriteriaOptions co;
  co.surface = surfaceOptions(slope, slopeY, maxAngle, mask);
  co.decide = decideMode;
  const std::vector<std::string> names = selectCriteria(criteriaList, rank);
  auto criteria = makeCriteria(names, grid, co);

  // Output arrays, allocated with the GIL held; filled without it.
  struct Out {
    py::array_t<double> best, margin, effective;
    py::array_t<bool> liquefied;
    std::vector<py::array_t<double>> fields;
    std::vector<double*> fieldData;
  };
  std::vector<Out> outs(criteria.size());
  py::dict specs;
  const auto n = static_cast<py::ssize_t>(frames);
  for (std::size_t c = 0; c < criteria.size(); ++c) {
    Out& o = outs[c];
    o.best = py::array_t<double>(n);
    o.margin = py::array_t<double>(n);
    o.effective = py::array_t<double>(n);
    o.liquefied = py::array_t<bool>(n);
    py::list fieldSpecs;
    for (const FieldSpec& f : criteria[c]->fields()) {
      o.fields.emplace_back(fieldShape(f.shape, frames, grid));
      o.fieldData.push_back(o.fields.back().mutable_data());
      fieldSpecs.append(specDict(f));
    }
    py::dict cs;
    cs["long_name"] = criteria[c]->longName();
    cs["fields"] = fieldSpecs;
    specs[py::str(names[c])] = cs;
  }
  std::vector<double*> best(criteria.size()), margin(criteria.size()), effective(criteria.size());
  std::vector<bool*> liquefied(criteria.size());
  for (std::size_t c = 0; c < criteria.size(); ++c) {
    best[c] = outs[c].best.mutable_data();
    margin[c] = outs[c].margin.mutable_data();
    effective[c] = outs[c].effective.mutable_data();
    liquefied[c] = outs[c].liquefied.mutable_data();
  }
  const double* data = values.data();
  const double* sigma = sigmaN.data();
  {
    py::gil_scoped_release release;
    const std::size_t cells = grid.cells();
    for (std::size_t k = 0; k < frames; ++k) {
      const FieldView view{&grid, data + k * cells};
      if (countValid(view) == 0)
        throw InputError("frame " + std::to_string(k) + ": every cell is missing");
      const CriterionContext ctx{sigma[k], tolerance};
      const std::vector<CriterionRecord> records = evaluateCriteria(criteria, view, ctx);
      for (std::size_t c = 0; c < criteria.size(); ++c) {
        const CriterionRecord& r = records[c];
        best[c][k] = r.best;
        margin[c][k] = r.margin;
        effective[c][k] = r.effectiveStress;
        liquefied[c][k] = r.liquefied;
        const auto& fs = criteria[c]->fields();
        for (std::size_t s = 0; s < fs.size(); ++s) {
          const std::size_t per = fieldSize(fs[s].shape, grid);
          double* dst = outs[c].fieldData[s] + k * per;
          const std::vector<double>& src = r.fields[s];
          for (std::size_t q = 0; q < per; ++q) dst[q] = q < src.size() ? src[q] : kMissing;
        }
      }
    }
  }
  py::dict records;
  for (std::size_t c = 0; c < criteria.size(); ++c) {
    py::dict rec;
    rec["best_average"] = outs[c].best;
    rec["margin"] = outs[c].margin;
    rec["effective_stress"] = outs[c].effective;
    rec["liquefied"] = outs[c].liquefied;
    py::dict fields;
    const auto& fs = criteria[c]->fields();
    for (std::size_t s = 0; s < fs.size(); ++s) fields[py::str(fs[s].name)] = outs[c].fields[s];
    rec["fields"] = fields;
    records[py::str(names[c])] = rec;
  }
  const py::list variables = resultsSchema(grid, criteria, names);
  py::dict result;
  result["variables"] = variables;
  result["names"] = names;
  result["specs"] = specs;
  result["records"] = records;
  result["rank"] = rank;
  return result;
}

py::dict readFrames(const std::string& path, const std::string& variable,
                    const std::vector<std::string>& dims, std::optional<bool> periodic,
                    std::optional<std::string> units, std::optional<long long> begin,
                    std::optional<long long> end) {
  io::ReadOptions ro;
  ro.variable = variable;
  ro.dims = dims;
  ro.periodic = periodic;
  ro.units = units;
  if (units) io::pressureUnitFactor(*units, "units");
  auto src = io::openFrames(path, ro);
  const Grid& g = src->grid();
  const auto count = static_cast<long long>(src->frameCount());
  long long a = begin.value_or(0), b = end.value_or(count);
  if (a < 0) a += count;
  if (b < 0) b += count;
  if (a < 0 || b > count || a >= b)
    throw InputError("frames " + std::to_string(a) + ":" + std::to_string(b) +
                     ": outside the file's " + std::to_string(count) + " frames");
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(b - a), static_cast<py::ssize_t>(g.nz())};
  if (g.rank() == 3) shape.push_back(static_cast<py::ssize_t>(g.ny()));
  shape.push_back(static_cast<py::ssize_t>(g.nx()));
  py::array_t<double> values(shape);
  py::array_t<double> times(b - a);
  std::vector<double> frameSigma;
  double* dst = values.mutable_data();
  {
    py::gil_scoped_release release;
    for (long long k = a; k < b; ++k) {
      Frame f = src->read(static_cast<std::size_t>(k));
      std::memcpy(dst + static_cast<std::size_t>(k - a) * g.cells(), f.values.data(),
                  g.cells() * sizeof(double));
      times.mutable_data()[k - a] = f.time ? *f.time : kMissing;
    }
  }
  py::dict r;
  r["values"] = values;
  r["z"] = g.z.centres;
  r["x"] = g.x.centres;
  if (g.rank() == 3) r["y"] = g.y.centres;
  r["periodic_x"] = g.x.periodic;
  r["periodic_y"] = g.rank() == 3 ? g.y.periodic : false;
  r["times"] = times;
  r["has_time"] = !src->times().empty();
  std::vector<long long> index;
  for (long long k = a; k < b; ++k) index.push_back(k);
  r["frame_index"] = index;
  const auto& s = src->sigmaN();
  std::vector<double> sig;
  if (s.size() == 1) sig.assign(static_cast<std::size_t>(b - a), s[0]);
  if (s.size() == src->frameCount() && s.size() != 1) sig.assign(s.begin() + a, s.begin() + b);
  r["sigma_n"] = sig;
  r["variable"] = src->variable();
  r["format"] = src->format();
  r["path"] = src->path();
  r["warnings"] = src->warnings();
  r["units"] = src->pressureUnits();
  r["unit_factor"] = src->unitFactor();
  r["where"] =
      src->format() == "csv" ? src->path() : src->path() + ": variable '" + src->variable() + "'";
  return r;
}

// One criterion on one frame, for liqcrit.surface() / planar(): the criterion object (and its
// workspace) is kept per thread between calls on the same grid and options, so a series of
// calls runs warm; returns the record as a dict.
py::dict record(py::object valuesObj, Array z, std::optional<Array> y, Array x, bool periodicX,
                bool periodicY, double sigmaN, double tolerance, const std::string& name, int slope,
                std::optional<int> slopeY, std::optional<double> maxAngle, const std::string& mask,
                bool decideMode) {
  requireRealNumbers(valuesObj, "values");
  const Array values = Array::ensure(valuesObj);
  if (!values) throw InputError("values: expected an array of numbers");
  struct Cached {
    std::string key;
    Grid grid;
    std::unique_ptr<Criterion> criterion;
  };
  thread_local Cached cache;
  std::string key = name + "|" + std::to_string(slope) + "|" + std::to_string(slopeY.value_or(-1)) +
                    "|" + std::to_string(maxAngle.value_or(-1.0)) + "|" + mask + "|" +
                    std::to_string(decideMode) + "|" + std::to_string(periodicX) +
                    std::to_string(periodicY);
  const auto sameAxis = [](const Axis& a, const Array& c) {
    return a.centres.size() == static_cast<std::size_t>(c.size()) &&
           std::equal(a.centres.begin(), a.centres.end(), c.data());
  };
  const bool hit = cache.criterion && cache.key == key && sameAxis(cache.grid.z, z) &&
                   sameAxis(cache.grid.x, x) &&
                   (y ? sameAxis(cache.grid.y, *y) : cache.grid.y.size() == 0);
  if (!hit) {
    Grid grid;
    grid.z = makeAxis("z", z, false);
    grid.x = makeAxis("x", x, periodicX);
    if (y) grid.y = makeAxis("y", *y, periodicY);
    CriteriaOptions co;
    co.surface = surfaceOptions(slope, slopeY, maxAngle, mask);
    co.decide = decideMode;
    selectCriteria(name, grid.rank());  // refuses a name not defined for this rank
    auto made = makeCriteria({name}, grid, co);
    cache.criterion = std::move(made.front());
    cache.grid = std::move(grid);
    cache.key = std::move(key);
  }
  const Grid& grid = cache.grid;
  if (static_cast<std::size_t>(values.size()) != grid.cells())
    throw InputError("values: " + std::to_string(values.size()) + " cells for a grid of " +
                     std::to_string(grid.cells()));
  if (!(sigmaN > 0.0) || !std::isfinite(sigmaN))
    throw InputError("sigma_n = " + std::to_string(sigmaN) +
                     " Pa: sigma_n must be a positive number of pascals");
  if (!(tolerance >= 0.0 && tolerance < 1.0))
    throw InputError("tolerance " + std::to_string(tolerance) + ": must be in [0, 1)");
  const FieldView view{&grid, values.data()};
  CriterionRecord r;
  {
    py::gil_scoped_release release;
    if (countValid(view) == 0) throw InputError("every cell of the frame is missing");
    checkFieldLimits(view);
    r = cache.criterion->evaluate(view, CriterionContext{sigmaN, tolerance});
  }
  // The record as the dict liqcrit.surface() / planar() return: scalars as Python numbers,
  // flags as bools, categories as strings (None when missing), geometry as numpy arrays.
  py::dict d;
  d["best_average"] = r.best;
  d["margin"] = r.margin;
  d["effective_stress"] = r.effectiveStress;
  d["liquefied"] = r.liquefied;
  const auto& specs = cache.criterion->fields();
  for (std::size_t f = 0; f < specs.size() && f < r.fields.size(); ++f) {
    const FieldSpec& spec = specs[f];
    if (spec.rank != 0 && spec.rank != grid.rank()) continue;
    const std::vector<double>& v = r.fields[f];
    const py::str field(spec.name);
    if (spec.shape == FieldShape::kScalar) {
      const double value = v.empty() ? kMissing : v[0];
      if (std::isnan(value)) {
        d[field] =
            spec.kind == FieldKind::kReal ? py::object(py::float_(value)) : py::object(py::none());
      } else if (spec.kind == FieldKind::kFlag) {
        d[field] = value != 0.0;
      } else if (spec.kind == FieldKind::kCategory) {
        d[field] = spec.categories.at(static_cast<std::size_t>(value));
      } else if (spec.kind == FieldKind::kInteger) {
        d[field] = static_cast<long long>(value);
      } else {
        d[field] = value;
      }
    } else if (spec.shape == FieldShape::kIntervals) {
      std::size_t n = 0;
      while (2 * n + 1 < v.size() && !std::isnan(v[2 * n])) ++n;
      py::array_t<double> a({static_cast<py::ssize_t>(n), py::ssize_t{2}});
      std::copy(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(2 * n), a.mutable_data());
      d[field] = a;
    } else if (spec.kind == FieldKind::kReal) {
      py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
      std::copy(v.begin(), v.end(), a.mutable_data());
      d[field] = a;
    } else {
      py::array_t<long long> a(static_cast<py::ssize_t>(v.size()));
      long long* out = a.mutable_data();
      for (double q : v) *out++ = std::isnan(q) ? -1 : static_cast<long long>(q);
      d[field] = a;
    }
  }
  d["criterion"] = name;
  return d;
}

// The field table of a criterion for maps of `rank`.
py::list fieldSpecs(const std::string& name, int rank) {
  Grid g = rank == 3 ? Grid::uniform3D(2, 2, 2, 1, 1, 1) : Grid::uniform2D(2, 2, 1, 1);
  auto made = makeCriteria({name}, g, CriteriaOptions{});
  py::list out;
  for (const FieldSpec& f : made.front()->fields()) out.append(specDict(f));
  return out;
}

bool zeroCopy(py::object obj) {
  if (!py::isinstance<py::array>(obj)) return false;
  const py::array in = py::reinterpret_borrow<py::array>(obj);
  const Array converted = Array::ensure(obj);
  return converted && converted.data() == in.data();
}

// The same criterion as liqcrit.surface() / planar() evaluate, in a C++ loop (warm workspace).
double cppSecondsPerCall(Array values, Array z, Array x, int repeats, const std::string& name) {
  Grid grid;
  grid.z = makeAxis("z", z, false);
  grid.x = makeAxis("x", x, true);
  CriteriaOptions co;
  auto criteria = makeCriteria({name}, grid, co);
  const FieldView view{&grid, values.data()};
  const CriterionContext ctx{1.0, kDefaultTolerance};
  py::gil_scoped_release release;
  evaluateCriteria(criteria, view, ctx);  // warm
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) evaluateCriteria(criteria, view, ctx);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / repeats;
}

py::list criteriaTable() {
  py::list out;
  for (const CriterionEntry& e : criterionList()) {
    py::dict d;
    d["name"] = e.name;
    d["summary"] = e.summary;
    d["rank"] = e.rank;
    d["always"] = e.always;
    d["default"] = e.byDefault;
    d["sufficient"] = e.sufficient;
    out.append(d);
  }
  return out;
}

// validate --roc (roc.hpp) as plain containers: the names of its JSON output.
py::dict rocDict(const validation::RocResult& roc, const validation::ValidationOptions& o) {
  py::dict d;
  d["levels"] = roc.levels;
  d["max_base_rate"] = o.rocOptions.maxBaseRate;
  py::list curves;
  for (const validation::RocCurve& c : roc.curves) {
    py::dict cd;
    cd["name"] = c.name;
    cd["recall"] = c.recall;
    cd["base_rate"] = c.baseRate;
    cd["partial_area"] = c.partialArea;
    curves.append(cd);
  }
  d["curves"] = curves;
  d["surface_recall"] = roc.surfaceRecall;
  d["surface_base_rate"] = roc.surfaceBaseRate;
  d["plane_recall_at_surface_base_rate"] = roc.planeRecallAtSurfaceBaseRate;
  d["surface_minus_plane"] =
      std::vector<double>{roc.difference.value, roc.difference.lo, roc.difference.hi};
  return d;
}

// validate --sensitivity (sensitivity.hpp): one dict a row, the names of its JSON output.
py::list sensitivityList(const std::vector<validation::SensitivityRow>& rows) {
  py::list out;
  for (const validation::SensitivityRow& s : rows) {
    py::dict d;
    d["option"] = s.parameter;
    d["value"] = s.value;
    d["events"] = s.events;
    for (const auto& [key, h] : {std::pair{"planar", s.plane}, std::pair{"surface", s.surface}}) {
      py::dict hd;
      hd["recall"] = h.recall;
      hd["base_rate"] = h.baseRate;
      hd["lift"] = h.lift;
      d[key] = hd;
    }
    out.append(d);
  }
  return out;
}

// liqcrit.validate(): the validation library's result as plain containers (the package builds
// the xarray Dataset), with the netCDF output's columns, and the ROC and sensitivity tables
// when asked for.
py::dict validateRuns(const std::vector<std::string>& runs,
                      const validation::ValidationOptions& o) {
  o.validate();
  if (runs.empty()) throw InputError("validate: no run files given");
  std::vector<validation::RunSeries> series;
  for (const std::string& p : runs)
    series.push_back(validation::readRunSeries(p, o.tolerance, o.criteriaFromMaps));
  const validation::ValidationResult r = validation::validateRuns(series, o);
  auto columns = [](const std::vector<validation::Column>& cols) {
    py::list out;
    for (const validation::Column& c : cols) {
      py::dict d;
      d["name"] = c.name;
      d["long_name"] = c.longName;
      d["units"] = c.units;
      d["type"] = c.type == validation::Column::Type::kDouble ? "float64"
                  : c.type == validation::Column::Type::kInt  ? "int32"
                                                              : "int8";
      d["values"] = py::array_t<double>(static_cast<py::ssize_t>(c.values.size()), c.values.data());
      out.append(d);
    }
    return out;
  };
  py::dict d;
  d["criteria"] = validation::criterionNames(r);
  d["criterion_columns"] = columns(validation::criterionColumns(r));
  d["event_columns"] = columns(validation::eventColumns(r));
  d["runs"] = r.runs;
  d["seconds"] = r.seconds;
  d["events_per_second"] =
      std::vector<double>{r.eventsPerSecond.value, r.eventsPerSecond.lo, r.eventsPerSecond.hi};
  d["share_max_p_above_sigma_n"] =
      std::vector<double>{r.maxAboveShare.value, r.maxAboveShare.lo, r.maxAboveShare.hi};
  d["largest_mean_p_over_sigma_n"] = r.largestMeanOverSigmaN;
  d["share_mean_p_above_sigma_n"] = r.shareMeanAbove;
  d["inertial_events"] = r.inertialEvents;
  d["criterion_interval"] = r.criterionInterval;
  d["runs_criteria_from_maps"] = r.runsCriteriaFromMaps;
  py::dict cg;  // the scale of the scored in-run criteria, as the runs state it
  cg["method"] = r.coarseGrain.method();
  cg["length"] = r.coarseGrain.kind == CoarseGrain::Kind::kLength
                     ? py::object(py::float_(r.coarseGrain.length))
                     : py::object(py::none());
  cg["description"] = r.coarseGrain.describe();
  d["coarse_grain"] = cg;
  if (r.roc.computed()) d["roc"] = rocDict(r.roc, o);
  if (!r.sensitivity.empty()) d["sensitivity"] = sensitivityList(r.sensitivity);
  return d;
}

// sigma_n from an attribute value (a number, one per frame, or text such as "2.4 MPa") and its
// `sigma_n_units`, exactly as the file readers read them (io::sigmaNFromAttributes).
std::vector<double> sigmaNFromAttrs(py::object value, const std::string& units, std::size_t frames,
                                    const std::string& where) {
  if (py::isinstance<py::str>(value))
    return io::sigmaNFromAttributes(std::nullopt, value.cast<std::string>(), units, frames, where);
  const Array a = Array::ensure(value);
  if (!a) throw InputError(where + ": expected a number, one per frame, or text such as '2.4 MPa'");
  return io::sigmaNFromAttributes(std::vector<double>(a.data(), a.data() + a.size()), std::nullopt,
                                  units, frames, where);
}

// A `periodic` attribute value as the readers read it: text (yes/true/1, no/false/0) or a
// number (non-zero: periodic); None for anything else.
std::optional<bool> periodicFromAttr(py::object value) {
  if (py::isinstance<py::str>(value)) return io::periodicFromText(value.cast<std::string>());
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  const Array a = Array::ensure(value);
  if (a && a.size() == 1) return a.data()[0] != 0.0;
  return std::nullopt;
}

// What the file reader finds about a file's map without reading a frame: sigma_n, periodicity.
py::dict fileMetadata(const std::string& path, const std::string& variable) {
  io::ReadOptions ro;
  ro.variable = variable;
  auto src = io::openFrames(path, ro);
  py::dict d;
  d["sigma_n"] = src->sigmaN();
  d["periodic_x"] = src->grid().x.periodic;
  d["periodic_y"] = src->grid().rank() == 3 ? src->grid().y.periodic : false;
  d["frames"] = src->frameCount();
  return d;
}

// The plausibility warnings of analyze (liqcrit/analysis/plausibility.hpp) over frames
// (frame, cells...) with their sigma_n and indices; each kind once.
std::vector<std::string> plausibility(Array values, Array sigmaN, std::vector<long long> index,
                                      const std::string& units, double unitFactor,
                                      const std::string& where) {
  const auto frames = static_cast<std::size_t>(values.ndim() > 0 ? values.shape(0) : 0);
  if (frames == 0 || static_cast<std::size_t>(sigmaN.size()) != frames || index.size() != frames)
    return {};
  const std::size_t cells = static_cast<std::size_t>(values.size()) / frames;
  const Grid grid = Grid::uniform2D(1, cells, 1.0, 1.0);
  analysis::PlausibilityCheck check(where, units, unitFactor);
  std::vector<std::string> out;
  for (std::size_t k = 0; k < frames; ++k) {
    const FieldView view{&grid, values.data() + k * cells};
    for (std::string& w : check.frame(static_cast<std::size_t>(index[k]), view, sigmaN.data()[k]))
      out.push_back(std::move(w));
  }
  return out;
}

// coarse_grain= as analyze --coarse-grain reads it; `model` needs the run file the map came
// from (a path, or a DataArray opened from one).
py::dict coarseGrainCheck(const std::string& text, std::optional<std::string> path,
                          bool checkModel) {
  const CoarseGrain cg = io::parseCoarseGrain(text, "coarse_grain");
  if (cg.kind == CoarseGrain::Kind::kModel && checkModel) {
    if (!path)
      throw InputError(
          "coarse_grain='model': needs the liqcrit simulate run file the map comes from (pass "
          "its path, or a DataArray opened from it); give a LENGTH in m for any other map");
    io::checkModelDiscretisation(*path, "coarse_grain='model'");
  }
  py::dict d;
  d["method"] = cg.method();
  d["length"] = cg.kind == CoarseGrain::Kind::kLength ? py::object(py::float_(cg.length))
                                                      : py::object(py::none());
  d["description"] = cg.describe();
  return d;
}

// Frames (nt, nz, [ny,] nx) filtered in z; only the z centres matter to the filter.
py::array_t<double> coarseGrainApply(const Array& values, const Array& z, const std::string& text) {
  const CoarseGrain cg = io::parseCoarseGrain(text, "coarse_grain");
  if (values.ndim() < 3 || values.ndim() > 4 || values.shape(1) != z.size())
    throw InputError("coarse_grain: frames must be (time, z, [y,] x) with len(z) rows");
  Grid g;
  g.z = makeAxis("z", z, false);
  const auto n = [&](py::ssize_t d) { return static_cast<std::size_t>(values.shape(d)); };
  g.x = Axis::uniform("x", n(values.ndim() - 1), 1.0);
  if (values.ndim() == 4) g.y = Axis::uniform("y", n(2), 1.0);
  py::array_t<double> out(std::vector<py::ssize_t>(values.shape(), values.shape() + values.ndim()));
  const std::size_t frames = n(0), cells = g.cells();
  const double* src = values.data();
  double* dst = out.mutable_data();
  {
    py::gil_scoped_release release;
    std::vector<double> f;
    for (std::size_t k = 0; k < frames; ++k) {
      checkFieldLimits(FieldView{&g, src + k * cells});  // as the criteria would, before the sums
      coarseGrain(cg, FieldView{&g, src + k * cells}, f);
      std::copy(f.begin(), f.end(), dst + k * cells);
    }
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_liqcrit, m) {
  m.doc() = "liqcrit's C++ core (use the liqcrit package)";
  io::prepareLibraries(false);
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  m.def("_analyze", &analyze, py::arg("values"), py::arg("z"), py::arg("y"), py::arg("x"),
        py::arg("periodic_x"), py::arg("periodic_y"), py::arg("sigma_n"), py::arg("tolerance"),
        py::arg("criteria"), py::arg("slope"), py::arg("slope_y"), py::arg("max_angle"),
        py::arg("mask"), py::arg("decide"));
  m.def("_read", &readFrames, py::arg("path"), py::arg("variable"), py::arg("dims"),
        py::arg("periodic"), py::arg("units"), py::arg("begin"), py::arg("end"));
  m.def("_zero_copy", &zeroCopy);
  m.def("_require_real", &requireRealNumbers, py::arg("values"), py::arg("where"));
  m.def("_record", &record);
  m.def("_field_specs", &fieldSpecs);
  m.def("_cpp_seconds_per_call", &cppSecondsPerCall);
  m.def("_criteria_table", &criteriaTable);
  m.def("_pressure_factor",
        [](const std::string& units) { return io::pressureUnitFactor(units, "units"); });
  m.def("_parse_pressure",
        [](const std::string& text) { return io::parsePressure(text, "sigma_n"); });
  m.def("_dimension_role", &io::dimensionRole, py::arg("name"), py::arg("axis"),
        py::arg("standard_name"), py::arg("has_positive"), py::arg("units"));
  m.def("_length_factor", &io::lengthFactor, py::arg("units"), py::arg("where"));
  m.def(
      "_validate",
      [](const std::vector<std::string>& runs, double muThreshold, double window, double block,
         double tolerance, double inertialRatio, int boot, int nullDraws, int shuffleDraws,
         const std::string& null, std::uint64_t seed, bool roc, bool sensitivity,
         double inertiaThreshold, const std::string& criteriaFromMaps) {
        validation::ValidationOptions o;
        if (!criteriaFromMaps.empty())
          o.criteriaFromMaps = io::parseCoarseGrain(criteriaFromMaps, "criteria_from_maps");
        o.muThreshold = muThreshold, o.window = window, o.block = block;
        o.tolerance = tolerance, o.inertialRatio = inertialRatio, o.boot = boot;
        o.nullDraws = nullDraws, o.shuffleDraws = shuffleDraws, o.null = null, o.seed = seed;
        o.roc = roc, o.sensitivity = sensitivity, o.inertiaThreshold = inertiaThreshold;
        return validateRuns(runs, o);
      },
      py::arg("runs"), py::arg("mu_threshold"), py::arg("window"), py::arg("block"),
      py::arg("tolerance"), py::arg("inertial_ratio"), py::arg("boot"), py::arg("null_draws"),
      py::arg("shuffle_draws"), py::arg("null"), py::arg("seed"), py::arg("roc") = false,
      py::arg("sensitivity") = false, py::arg("inertia_threshold") = 0.1,
      py::arg("criteria_from_maps") = std::string());
  m.def("_sigma_n_from_attrs", &sigmaNFromAttrs, py::arg("value"), py::arg("units"),
        py::arg("frames"), py::arg("where"));
  m.def("_periodic_from_attr", &periodicFromAttr);
  m.def("_file_metadata", &fileMetadata, py::arg("path"), py::arg("variable"));
  m.def("_plausibility", &plausibility, py::arg("values"), py::arg("sigma_n"), py::arg("index"),
        py::arg("units"), py::arg("unit_factor"), py::arg("where"));
  m.def("_coarse_grain_check", &coarseGrainCheck, py::arg("text"), py::arg("path"),
        py::arg("check_model") = true);
  m.def("_coarse_grain_apply", &coarseGrainApply, py::arg("values"), py::arg("z"), py::arg("text"));
  m.attr("default_tolerance") = kDefaultTolerance;
  m.attr("results_schema_version") = io::kResultsSchemaVersion;
}
