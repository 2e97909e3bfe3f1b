#include "reader_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <utility>

#include "liqcrit/error.hpp"

namespace liqcrit::io::detail {

const char* roleName(Role r) {
  switch (r) {
    case Role::kTime:
      return "time";
    case Role::kZ:
      return "z";
    case Role::kY:
      return "y";
    case Role::kX:
      return "x";
  }
  return "?";
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

std::string shortText(const std::string& s) {
  return liqcrit::shortened(s, 37);
}

std::optional<bool> parseYesNo(std::string_view s) {
  const std::string l = lower(trim(s));
  if (l == "yes" || l == "true" || l == "1") return true;
  if (l == "no" || l == "false" || l == "0") return false;
  return std::nullopt;
}

bool containsPressure(std::string_view s) {
  const std::string l = lower(s);
  return l.find("pressure") != std::string::npos || l.find("pore_p") != std::string::npos;
}

std::optional<Role> roleFromName(std::string_view name) {
  // Names researchers' tools actually use for these axes; anything else needs an `axis` or
  // `standard_name` attribute, or explicit dims. Kept short so that a dimension that means
  // something else (a species, a sensor) is never taken for a grid axis by accident.
  static const std::set<std::string> kTime = {
      "time", "t",    "times", "frame",    "frames",    "record",    "rec",
      "nt",   "step", "steps", "snapshot", "snapshots", "frame_time"};
  static const std::set<std::string> kZ = {"z",     "zc",       "z_c",      "nz",   "height",
                                           "depth", "level",    "lev",      "row",  "rows",
                                           "layer", "z_centre", "z_center", "zdim", "z_dim"};
  static const std::set<std::string> kY = {"y",        "yc",       "y_c",  "ny",
                                           "y_centre", "y_center", "ydim", "y_dim"};
  static const std::set<std::string> kX = {"x",        "xc",       "x_c",    "nx",
                                           "col",      "cols",     "column", "columns",
                                           "x_centre", "x_center", "xdim",   "x_dim"};
  const std::string n = lower(trim(name));
  if (kTime.count(n)) return Role::kTime;
  if (kZ.count(n)) return Role::kZ;
  if (kY.count(n)) return Role::kY;
  if (kX.count(n)) return Role::kX;
  return std::nullopt;
}

std::optional<Role> roleFromAxis(std::string_view axis) {
  const std::string a = lower(trim(axis));
  if (a == "x") return Role::kX;
  if (a == "y") return Role::kY;
  if (a == "z") return Role::kZ;
  if (a == "t") return Role::kTime;
  return std::nullopt;
}

std::optional<Role> roleFromStandardName(std::string_view standardName) {
  const std::string s = lower(trim(standardName));
  if (s == "time") return Role::kTime;
  if (s == "projection_x_coordinate") return Role::kX;
  if (s == "projection_y_coordinate") return Role::kY;
  if (s == "height" || s == "depth" || s == "altitude" || s.rfind("height_above", 0) == 0 ||
      s.rfind("depth_below", 0) == 0)
    return Role::kZ;
  return std::nullopt;
}

Role roleFromOption(const std::string& s, const std::string& where) {
  const std::string l = lower(trim(s));
  if (l == "time" || l == "t" || l == "frame") return Role::kTime;
  if (l == "z") return Role::kZ;
  if (l == "y") return Role::kY;
  if (l == "x") return Role::kX;
  throw InputError(where + ": dimension role '" + shortened(s) + "' is not one of time, z, y, x");
}

double lengthUnitFactor(const std::string& units, const std::string& where) {
  const std::string u = lower(trim(units));
  if (u.empty() || u == "m" || u == "meter" || u == "meters" || u == "metre" || u == "metres")
    return 1.0;
  if (u == "mm" || u == "millimeter" || u == "millimeters" || u == "millimetre" ||
      u == "millimetres")
    return 1e-3;
  if (u == "cm" || u == "centimeter" || u == "centimeters" || u == "centimetre" ||
      u == "centimetres")
    return 1e-2;
  if (u == "dm") return 1e-1;
  if (u == "km" || u == "kilometer" || u == "kilometers" || u == "kilometre" || u == "kilometres")
    return 1e3;
  if (u == "um" || u == "\xc2\xb5m" || u == "micrometer" || u == "micrometre" || u == "micron" ||
      u == "microns")
    return 1e-6;
  throw InputError(where + ": units '" + shortText(units) +
                   "' are not a length unit liqcrit converts (m, mm, cm, dm, km, um)");
}

double timeUnitFactor(const std::string& units, const std::string& where) {
  std::string u = lower(trim(units));
  const std::size_t since = u.find(" since ");
  if (since != std::string::npos) u = trim(u.substr(0, since));
  if (u.empty() || u == "s" || u == "sec" || u == "secs" || u == "second" || u == "seconds")
    return 1.0;
  if (u == "ms" || u == "msec" || u == "millisecond" || u == "milliseconds") return 1e-3;
  if (u == "us" || u == "microsecond" || u == "microseconds") return 1e-6;
  if (u == "min" || u == "mins" || u == "minute" || u == "minutes") return 60.0;
  if (u == "h" || u == "hr" || u == "hrs" || u == "hour" || u == "hours") return 3600.0;
  if (u == "d" || u == "day" || u == "days") return 86400.0;
  throw InputError(where + ": units '" + shortText(units) +
                   "' are not a time unit liqcrit converts (s, ms, us, min, h, d, or '<unit> "
                   "since <date>')");
}

double parsePressureText(const std::string& text, const std::string& where) {
  const std::string t = trim(text);
  double v = 0.0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || !std::isfinite(v))
    throw InputError(where + ": '" + shortened(text) + "' is not a number");
  const std::string rest = trim(std::string_view(ptr, static_cast<std::size_t>(last - ptr)));
  return v * pressureUnitFactor(rest, where);
}

double ValueDecoder::decode(double raw) const {
  if (std::isnan(raw)) return kMissing;
  for (double m : missing) {
    if (raw == m) return kMissing;
  }
  if (unsignedBits > 0 && raw < 0.0) raw += std::ldexp(1.0, unsignedBits);
  if (validMin && raw < *validMin) return kMissing;
  if (validMax && raw > *validMax) return kMissing;
  const double v = (raw * scale + offset) * unitFactor;
  return std::isfinite(v) ? v : kMissing;
}

bool ValueDecoder::branchFree() const {
  // A NaN marker never equals a stored value (decode() maps NaN to missing anyway).
  int markers = 0;
  for (double m : missing)
    if (!std::isnan(m)) ++markers;
  return markers <= 2 && unsignedBits == 0 && !validMin && !validMax;
}

void checkRoleOptionCount(std::size_t rank, const ReadOptions& options, const std::string& where) {
  if (!options.dims.empty() && options.dims.size() != rank)
    throw InputError(where + " has " + std::to_string(rank) + " dimensions but " +
                     std::to_string(options.dims.size()) + " dimension roles were given (" +
                     joinList(options.dims) + ")");
}

void readCfDecoding(const AttributeNumbers& numbers, const AttributeText& text, bool withUnits,
                    const std::string& where, ValueDecoder& dec) {
  const auto number = [&](const char* name) -> std::optional<double> {
    auto v = numbers(name);
    if (!v) return std::nullopt;
    return (*v)[0];
  };
  // CF decoding attributes are numbers; a text one would silently decode nothing.
  for (const char* name : {"_FillValue", "missing_value", "valid_range", "valid_min", "valid_max",
                           "scale_factor", "add_offset"}) {
    if (!numbers(name)) {
      if (const auto t = text(name))
        throw InputError(where + ": attribute '" + name + "' is text ('" +
                         (t->size() > 40 ? t->substr(0, 40) + "..." : *t) +
                         "'); CF requires a number");
    }
  }
  if (auto m = numbers("missing_value"))
    dec.missing.insert(dec.missing.end(), m->begin(), m->end());
  if (auto r = numbers("valid_range"); r && r->size() >= 2) {
    dec.validMin = (*r)[0];
    dec.validMax = (*r)[1];
  }
  if (auto v = number("valid_min")) dec.validMin = *v;
  if (auto v = number("valid_max")) dec.validMax = *v;
  if (auto v = number("scale_factor")) dec.scale = *v;
  if (auto v = number("add_offset")) dec.offset = *v;
  dec.unitsText = text("units");
  if (withUnits) dec.unitFactor = pressureUnitFactor(dec.unitsText.value_or(""), where);
}

void settlePressureUnits(ValueDecoder& dec, const std::optional<std::string>& override,
                         const std::string& where, std::vector<std::string>& warnings) {
  if (override) {
    dec.unitFactor = pressureUnitFactor(*override, "--units");
  } else if (dec.unitsText && !trim(*dec.unitsText).empty()) {
    dec.unitFactor = pressureUnitFactor(*dec.unitsText, where);
  } else {
    dec.unitFactor = 1.0;
    warnings.push_back(where + " has no units; read as Pa (give --units to override)");
  }
}

void finishCoordinate(Role role, const ValueDecoder& decoder, const CoordinateAttributes& a,
                      const std::string& where, std::vector<double> c, DimSpec& spec) {
  double factor =
      role == Role::kTime ? timeUnitFactor(a.units, where) : lengthUnitFactor(a.units, where);
  // CF: a vertical coordinate named depth (or with standard_name depth...) without `positive`
  // increases downwards.
  const bool depth = lower(trim(spec.name)) == "depth" || lower(trim(a.standardName)) == "depth" ||
                     lower(trim(a.standardName)).rfind("depth_below", 0) == 0;
  const std::string positive = lower(trim(a.positive));
  if (role == Role::kZ && (positive == "down" || (positive.empty() && depth))) factor = -factor;
  for (double& v : c) v = decoder.decode(v) * factor;
  spec.coords = std::move(c);
  if (role == Role::kX || role == Role::kY) {
    if (a.periodicText) {
      if (const std::optional<bool> p = parseYesNo(*a.periodicText)) spec.periodic = *p;
    } else if (a.periodicNumber) {
      spec.periodic = *a.periodicNumber != 0.0;
    }
  }
}

std::size_t maxFrameCells() {
  const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGE_SIZE);
  const double memory =
      pages > 0 && pageSize > 0 ? static_cast<double>(pages) * static_cast<double>(pageSize) : 8e9;
  return static_cast<std::size_t>(
      std::min(static_cast<double>(std::size_t{1} << 31), memory / 32.0));
}

void refuseHugeDimension(const DimSpec& spec, const std::string& where) {
  const std::size_t most = maxFrameCells();
  if (spec.length > most)
    throw InputError(where + ": dimension '" + shortened(spec.name) + "' has length " +
                     std::to_string(spec.length) + ", more than this machine can read (at most " +
                     std::to_string(most) + "; a damaged header?)");
}

namespace {

// A small or corrupt file can declare absurd sizes; refuse before allocating (maxFrameCells).
void refuseHugeFrames(const std::vector<std::size_t>& lengths, int timeDim,
                      const std::string& where) {
  const std::size_t rank = lengths.size();
  const std::size_t maxCells = maxFrameCells();
  std::size_t cells = 1;
  for (std::size_t d = 0; d < rank; ++d) {
    if (static_cast<int>(d) == timeDim) continue;
    if (lengths[d] > maxCells / cells) {
      std::string shape;
      for (std::size_t e = 0; e < rank; ++e)
        if (static_cast<int>(e) != timeDim)
          shape += (shape.empty() ? "" : " x ") + std::to_string(lengths[e]);
      throw InputError(where + ": one frame of " + shape + " cells is larger than this machine " +
                       "can analyse (at most " + std::to_string(maxCells) +
                       " cells; a damaged header?)");
    }
    cells *= lengths[d];
  }
}

// The axis of `role` (dimension index `d`, -1: absent): its coordinates checked (same length,
// finite, strictly monotone), a decreasing one flipped (reversed[d] set), periodicity from the
// option, else the file, else `defaultPeriodic` (z is never periodic).
Axis layoutAxis(const std::vector<DimSpec>& dims, int d, Role role, bool defaultPeriodic,
                const ReadOptions& options, const std::string& where, std::vector<bool>& reversed) {
  Axis a;
  if (d < 0) return a;
  const DimSpec& spec = dims[static_cast<std::size_t>(d)];
  a.name = spec.name;
  if (spec.coords) {
    const std::vector<double>& c = *spec.coords;
    if (c.size() != spec.length)
      throw InputError(where + ": coordinate '" + spec.name + "' has " + std::to_string(c.size()) +
                       " values for a dimension of length " + std::to_string(spec.length));
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (!std::isfinite(c[i]))
        throw InputError(where + ": coordinate '" + spec.name + "' has a missing value at index " +
                         std::to_string(i));
    }
    const bool decreasing = c.size() > 1 && c[1] < c[0];
    for (std::size_t i = 1; i < c.size(); ++i) {
      if (decreasing ? !(c[i] < c[i - 1]) : !(c[i] > c[i - 1]))
        throw InputError(where + ": coordinate '" + spec.name +
                         "' is not strictly monotone (index " + std::to_string(i - 1) + ": " +
                         std::to_string(c[i - 1]) + ", index " + std::to_string(i) + ": " +
                         std::to_string(c[i]) + ")");
    }
    a.centres = c;
    if (decreasing) {
      std::reverse(a.centres.begin(), a.centres.end());
      reversed[static_cast<std::size_t>(d)] = true;
    }
  } else {
    a.centres = Axis::uniform(spec.name, spec.length, 1.0).centres;
  }
  if (role != Role::kZ) {
    a.periodic = options.periodic.value_or(spec.periodic.value_or(defaultPeriodic));
  }
  return a;
}

std::optional<bool> periodicOf(const CoordinateAttributes& a) {
  if (a.periodicText) return parseYesNo(*a.periodicText);
  if (a.periodicNumber) return *a.periodicNumber != 0.0;
  return std::nullopt;
}
}  // namespace

void applyMapPeriodic(std::vector<DimSpec>& dims, const CoordinateAttributes& variable,
                      const CoordinateAttributes& global) {
  std::optional<bool> p = periodicOf(variable);
  if (!p) p = periodicOf(global);
  if (!p) return;
  for (DimSpec& d : dims)
    if (!d.periodic) d.periodic = p;
}

FrameLayout::FrameLayout(const std::vector<DimSpec>& dims, const ReadOptions& options,
                         const std::string& where) {
  const std::size_t rank = dims.size();
  if (rank < 2 || rank > 4)
    throw InputError(where + " has rank " + std::to_string(rank) +
                     "; a pressure map needs 2 to 4 dimensions ((time,) z, (y,) x)");
  // The readers have set the roles, from --dims or from the file.
  std::vector<Role> roles(rank);
  for (std::size_t d = 0; d < rank; ++d) {
    if (!dims[d].role)
      throw InputError(where + ": dimension '" + dims[d].name +
                       "' is not recognised as time, z, y or x (rename it, give its coordinate "
                       "variable an axis attribute, or pass the dimension roles with --dims)");
    roles[d] = *dims[d].role;
  }
  int pos[4] = {-1, -1, -1, -1};
  for (std::size_t d = 0; d < rank; ++d) {
    const int r = static_cast<int>(roles[d]);
    if (pos[r] >= 0)
      throw InputError(where + ": dimensions '" + dims[static_cast<std::size_t>(pos[r])].name +
                       "' and '" + dims[d].name + "' are both taken as " + roleName(roles[d]));
    pos[r] = static_cast<int>(d);
  }
  if (pos[static_cast<int>(Role::kZ)] < 0 || pos[static_cast<int>(Role::kX)] < 0) {
    std::vector<std::string> names;
    for (const auto& d : dims) names.push_back(d.name);
    throw InputError(where + ": dimensions (" + joinList(names) + ") do not include both z and x");
  }
  timeDim_ = pos[static_cast<int>(Role::kTime)];

  lengths_.resize(rank);
  for (std::size_t d = 0; d < rank; ++d) {
    refuseHugeDimension(dims[d], where);
    lengths_[d] = dims[d].length;
    if (dims[d].length == 0)
      throw InputError(where + ": dimension '" + dims[d].name + "' has length 0 (" +
                       (roles[d] == Role::kTime ? "no frames" : "empty grid") + ")");
  }

  refuseHugeFrames(lengths_, timeDim_, where);

  // Axes: coordinates checked, decreasing ones flipped.
  std::vector<bool> reversed(rank, false);
  auto makeAxis = [&](Role role, bool defaultPeriodic) {
    return layoutAxis(dims, pos[static_cast<int>(role)], role, defaultPeriodic, options, where,
                      reversed);
  };
  grid_.z = makeAxis(Role::kZ, false);
  grid_.y = makeAxis(Role::kY, false);
  grid_.x = makeAxis(Role::kX, false);

  if (timeDim_ >= 0) {
    const DimSpec& t = dims[static_cast<std::size_t>(timeDim_)];
    frameCount_ = t.length;
    if (t.coords) {
      if (t.coords->size() != t.length)
        throw InputError(where + ": time coordinate '" + t.name + "' has " +
                         std::to_string(t.coords->size()) + " values for " +
                         std::to_string(t.length) + " frames");
      times_ = *t.coords;
    }
  }

  outStride_.assign(rank, 0);
  const auto nx = static_cast<std::ptrdiff_t>(grid_.nx());
  const auto ny = static_cast<std::ptrdiff_t>(grid_.ny());
  for (std::size_t d = 0; d < rank; ++d) {
    std::ptrdiff_t s = 0;
    if (roles[d] == Role::kX) s = 1;
    if (roles[d] == Role::kY) s = nx;
    if (roles[d] == Role::kZ) s = nx * ny;
    if (reversed[d]) {
      outBase_ += static_cast<std::ptrdiff_t>(lengths_[d] - 1) * s;
      s = -s;
    }
    outStride_[d] = s;
  }
  // Identity: no flip, and the dimensions longer than 1 (time is read one frame at a time) have
  // the row-major strides of the output, last one fastest.
  identity_ = outBase_ == 0;
  std::ptrdiff_t expected = 1;
  for (std::size_t d = rank; d-- > 0;) {
    if (static_cast<int>(d) == timeDim_ || lengths_[d] == 1) continue;
    if (outStride_[d] != expected) identity_ = false;
    expected *= static_cast<std::ptrdiff_t>(lengths_[d]);
  }
}

std::vector<std::size_t> FrameLayout::start(std::size_t index) const {
  std::vector<std::size_t> s(rank(), 0);
  if (timeDim_ >= 0) s[static_cast<std::size_t>(timeDim_)] = index;
  return s;
}

std::vector<std::size_t> FrameLayout::count() const {
  std::vector<std::size_t> c = lengths_;
  if (timeDim_ >= 0) c[static_cast<std::size_t>(timeDim_)] = 1;
  return c;
}

void FrameLayout::scatter(const double* raw, const ValueDecoder& decoder,
                          std::vector<double>& out) const {
  out.assign(grid_.cells(), kMissing);
  const std::vector<std::size_t> n = count();
  const std::size_t r = n.size();
  std::vector<std::size_t> idx(r, 0);
  std::ptrdiff_t o = outBase_;
  const std::size_t total = grid_.cells();
  // Odometer over the stored order (last dimension fastest), tracking the output offset.
  for (std::size_t c = 0; c < total; ++c) {
    out[static_cast<std::size_t>(o)] = decoder.decode(raw[c]);
    for (std::size_t d = r; d-- > 0;) {
      if (++idx[d] < n[d]) {
        o += outStride_[d];
        break;
      }
      o -= outStride_[d] * static_cast<std::ptrdiff_t>(n[d] - 1);
      idx[d] = 0;
    }
  }
}

void FrameLayout::decodeInPlace(const ValueDecoder& decoder, std::vector<double>& values) {
  if (!decoder.branchFree()) {
    for (double& v : values) v = decoder.decode(v);
    return;
  }
  // decode() as one loop without branches, which the compiler vectorises: a NaN value decodes
  // to NaN and so fails the finiteness test; the (at most two) markers are compared with every
  // value, a missing one being NaN, which equals nothing (a file's default _FillValue is the
  // common case).
  std::array<double, 2> marker = {kMissing, kMissing};
  std::size_t markers = 0;
  for (double m : decoder.missing)
    if (!std::isnan(m)) marker[markers++] = m;
  const double m0 = marker[0], m1 = marker[1];
  const double scale = decoder.scale, offset = decoder.offset, factor = decoder.unitFactor;
  for (double& v : values) {
    const double d = (v * scale + offset) * factor;
    v = std::isfinite(d) && v != m0 && v != m1 ? d : kMissing;
  }
}

void LayoutSource::adopt(FrameLayout layout) {
  grid_ = layout.grid();
  frameCount_ = layout.frameCount();
  times_ = layout.times();
  layout_.emplace(std::move(layout));
}

Frame LayoutSource::read(std::size_t index) {
  if (index >= frameCount_)
    throw InputError(path_ + ": variable '" + variable_ + "': frame " + std::to_string(index) +
                     " is out of range (the file has " + std::to_string(frameCount_) + " frames)");
  const std::vector<std::size_t> cnt = layout_->count();
  std::size_t n = 1;
  for (std::size_t c : cnt) n *= c;
  Frame f;
  f.index = index;
  if (index < times_.size() && std::isfinite(times_[index])) f.time = times_[index];
  if (sigmaN_.size() == 1 && std::isfinite(sigmaN_[0])) f.sigmaN = sigmaN_[0];
  if (sigmaN_.size() == frameCount_ && frameCount_ > 1 && std::isfinite(sigmaN_[index]))
    f.sigmaN = sigmaN_[index];
  if (layout_->storedInOutputOrder()) {
    f.values.resize(n);
    readRaw(layout_->start(index), cnt, f.values);
    FrameLayout::decodeInPlace(decoder_, f.values);
  } else {
    raw_.resize(n);
    readRaw(layout_->start(index), cnt, raw_);
    layout_->scatter(raw_.data(), decoder_, f.values);
  }
  return f;
}

std::string joinList(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) s += ", ";
    s += items[i];
  }
  return s;
}

std::size_t choosePressureCandidate(const std::vector<std::string>& names,
                                    const std::vector<bool>& pressureLike,
                                    const std::vector<std::string>& described,
                                    const std::string& path, const std::string& kind) {
  if (names.size() == 1) return 0;
  std::size_t chosen = names.size(), count = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (pressureLike[i]) {
      chosen = i;
      ++count;
    }
  }
  if (count == 1) return chosen;
  throw InputError(path + ": several " + kind + "s could be the pressure map (" +
                   joinList(described) + "); choose one with --var");
}

std::optional<std::vector<double>> sigmaNFromAttribute(std::optional<std::vector<double>> numbers,
                                                       const std::optional<std::string>& text,
                                                       const std::string& units,
                                                       std::size_t frameCount,
                                                       const std::string& where) {
  if (numbers) {
    if (numbers->size() != 1 && numbers->size() != frameCount)
      throw InputError(where + " has " + std::to_string(numbers->size()) +
                       " values; expected 1 or one per frame (" + std::to_string(frameCount) + ")");
    const double f = pressureUnitFactor(units, where + " (sigma_n_units)");
    for (double& x : *numbers) x *= f;
    return numbers;
  }
  if (text)
    return std::vector<double>{
        parsePressureText(units.empty() ? *text : *text + " " + units, where)};
  return std::nullopt;
}

}  // namespace liqcrit::io::detail
