// netCDF reader (classic, 64-bit offset, CDF5 and netCDF-4) through the netCDF C API.
//
// Open: find the pressure variable, give each of its dimensions a role (time, z, y, x) from the
// coordinate variable's `axis`, the dimension name or the coordinate's `standard_name`, read the
// coordinates (small), sigma_n and the decoding attributes. Frames are then read one at a time
// with nc_get_vara_double over a single time index, so a long series is never in memory.
// Recognition rules are documented for users in docs/io.md.
#include <netcdf.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/error.hpp"
#include "liqcrit/io/schema.hpp"
#include "reader_common.hpp"
#include "readers.hpp"

namespace liqcrit::io::detail {
namespace {

bool isNumericType(nc_type t) {
  switch (t) {
    case NC_BYTE:
    case NC_SHORT:
    case NC_INT:
    case NC_FLOAT:
    case NC_DOUBLE:
    case NC_UBYTE:
    case NC_USHORT:
    case NC_UINT:
    case NC_INT64:
    case NC_UINT64:
      return true;
    default:
      return false;
  }
}

// Thin helpers over one open file; every netCDF status becomes an InputError naming the file.
class Nc {
 public:
  explicit Nc(std::string path) : path_(std::move(path)) {}

  const std::string& path() const { return path_; }

  void check(int status, const std::string& what) const {
    if (status != NC_NOERR) throw InputError(path_ + ": " + what + ": " + nc_strerror(status));
  }

  std::string varName(int gid, int varid) const {
    char name[NC_MAX_NAME + 1] = {};
    check(nc_inq_varname(gid, varid, name), "cannot read a variable name");
    return name;
  }
  std::string dimName(int gid, int dimid) const {
    char name[NC_MAX_NAME + 1] = {};
    check(nc_inq_dimname(gid, dimid, name), "cannot read a dimension name");
    return name;
  }
  std::size_t dimLen(int gid, int dimid) const {
    std::size_t n = 0;
    check(nc_inq_dimlen(gid, dimid, &n),
          "cannot read the length of dimension '" + dimName(gid, dimid) + "'");
    return n;
  }
  std::vector<int> varDims(int gid, int varid) const {
    int nd = 0;
    check(nc_inq_varndims(gid, varid, &nd), "cannot read variable '" + varName(gid, varid) + "'");
    std::vector<int> dims(static_cast<std::size_t>(nd));
    if (nd > 0) check(nc_inq_vardimid(gid, varid, dims.data()), "cannot read dimensions");
    return dims;
  }
  nc_type varType(int gid, int varid) const {
    nc_type t = NC_NAT;
    check(nc_inq_vartype(gid, varid, &t), "cannot read the type of '" + varName(gid, varid) + "'");
    return t;
  }
  std::string describe(int gid, int varid) const {
    std::string s = varName(gid, varid);
    s.push_back('(');
    const std::vector<int> dims = varDims(gid, varid);
    for (std::size_t d = 0; d < dims.size(); ++d) {
      if (d) s.push_back(',');
      s.append(dimName(gid, dims[d]));
    }
    s.push_back(')');
    return s;
  }

  // Attribute as text (NC_CHAR or a single NC_STRING); nullopt when absent or not text.
  std::optional<std::string> text(int gid, int varid, const char* name) const {
    nc_type t = NC_NAT;
    std::size_t len = 0;
    if (nc_inq_att(gid, varid, name, &t, &len) != NC_NOERR) return std::nullopt;
    if (t == NC_CHAR) {
      std::string s(len, '\0');
      if (len > 0) check(nc_get_att_text(gid, varid, name, s.data()), "cannot read attribute");
      while (!s.empty() && s.back() == '\0') s.pop_back();
      return s;
    }
    if (t == NC_STRING && len >= 1) {
      std::vector<char*> v(len, nullptr);
      check(nc_get_att_string(gid, varid, name, v.data()), "cannot read attribute");
      std::string s = v[0] ? v[0] : "";
      nc_free_string(len, v.data());
      return s;
    }
    return std::nullopt;
  }
  // Attribute as numbers; nullopt when absent or not numeric.
  std::optional<std::vector<double>> numbers(int gid, int varid, const char* name) const {
    nc_type t = NC_NAT;
    std::size_t len = 0;
    if (nc_inq_att(gid, varid, name, &t, &len) != NC_NOERR) return std::nullopt;
    if (!isNumericType(t) || len == 0) return std::nullopt;
    std::vector<double> v(len);
    check(nc_get_att_double(gid, varid, name, v.data()),
          std::string("cannot read attribute '") + name + "'");
    return v;
  }
  std::optional<double> number(int gid, int varid, const char* name) const {
    auto v = numbers(gid, varid, name);
    if (!v) return std::nullopt;
    return (*v)[0];
  }

 private:
  std::string path_;
};

// Decoding attributes of a numeric variable (CF: _FillValue, missing_value, valid_*,
// scale_factor, add_offset, _Unsigned).
ValueDecoder decoderFor(const Nc& nc, int gid, int varid, bool withUnits,
                        const std::string& where) {
  ValueDecoder dec;
  const nc_type t = nc.varType(gid, varid);
  if (auto f = nc.numbers(gid, varid, "_FillValue")) {
    dec.missing.push_back((*f)[0]);
  } else if (t == NC_FLOAT) {
    // Unwritten float data reads as the default fill value; it is never a real pressure.
    dec.missing.push_back(static_cast<double>(NC_FILL_FLOAT));
  } else if (t == NC_DOUBLE) {
    dec.missing.push_back(NC_FILL_DOUBLE);
  }
  readCfDecoding([&](const char* name) { return nc.numbers(gid, varid, name); },
                 [&](const char* name) { return nc.text(gid, varid, name); }, withUnits, where,
                 dec);
  if (auto u = nc.text(gid, varid, "_Unsigned"); u && lower(*u) == "true") {
    if (t == NC_BYTE) dec.unsignedBits = 8;
    if (t == NC_SHORT) dec.unsignedBits = 16;
    if (t == NC_INT) dec.unsignedBits = 32;
  }
  return dec;
}

struct CoordVar {
  int gid = -1, varid = -1;
};

// Finds a variable by name in group gid, then in its ancestors (CF lets coordinates live above).
std::optional<CoordVar> findVar(int gid, const std::string& name) {
  for (int g = gid;;) {
    int varid = -1;
    if (nc_inq_varid(g, name.c_str(), &varid) == NC_NOERR) return CoordVar{g, varid};
    int parent = -1;
    if (nc_inq_grp_parent(g, &parent) != NC_NOERR) return std::nullopt;
    g = parent;
  }
}

class NetcdfSource final : public LayoutSource {
 public:
  NetcdfSource(const std::string& path, const ReadOptions& options) : nc_(path) {
    path_ = path;
    format_ = "netcdf";
    int ncid = -1;
    const int status = nc_open(path.c_str(), NC_NOWRITE, &ncid);
    if (status != NC_NOERR)
      throw InputError(path + ": cannot open as netCDF (" + nc_strerror(status) +
                       "; truncated or corrupt file?)");
    ncid_ = ncid;
    checkReadableSchema(path, nc_.text(ncid, NC_GLOBAL, "liqcrit_schema"),
                        nc_.number(ncid, NC_GLOBAL, "liqcrit_schema_version"));
    if (nc_.text(ncid, NC_GLOBAL, "liqcrit_complete").value_or("yes") == "no")
      warnings_.push_back(path +
                          ": the file is not marked complete (still being written, or its writer "
                          "stopped early); reading the frames it holds");
    locateVariable(options);
    describeDimensions(options);
    const std::string where = path + ": variable '" + variable_ + "'";
    decoder_ = decoderFor(nc_, gid_, varid_, false, where);
    settlePressureUnits(decoder_, options.units, where, warnings_);
    pressureUnits_ = options.units.value_or(decoder_.unitsText.value_or(""));
    unitFactor_ = decoder_.unitFactor;
    readSigmaN();
    skipChunkCacheForOneFrameChunks();
  }
  ~NetcdfSource() override {
    if (ncid_ >= 0) nc_close(ncid_);
  }
  NetcdfSource(const NetcdfSource&) = delete;
  NetcdfSource& operator=(const NetcdfSource&) = delete;

 protected:
  void readRaw(const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
               std::vector<double>& raw) override {
    nc_.check(nc_get_vara_double(gid_, varid_, start.data(), count.data(), raw.data()),
              "variable '" + variable_ + "': cannot read frame " +
                  std::to_string(layout_->timeDim() >= 0
                                     ? start[static_cast<std::size_t>(layout_->timeDim())]
                                     : 0));
  }

 private:
  // Chunks one frame deep along time are each read once (frames are read one at a time), so the
  // chunk cache only adds a copy: without it HDF5 reads a whole chunk straight into the frame
  // (on a 1024 x 1024 frame in one chunk, 8 MB less memory touched). Chunks that span several
  // frames keep the cache, which saves rereading (and inflating) them frame after frame. Only a
  // speed setting: a failure leaves the default cache.
  void skipChunkCacheForOneFrameChunks() {
    int storage = 0;
    std::vector<std::size_t> chunks(layout_->rank(), 0);
    if (nc_inq_var_chunking(gid_, varid_, &storage, chunks.data()) != NC_NOERR ||
        storage != NC_CHUNKED)
      return;
    const int t = layout_->timeDim();
    if (t < 0 || chunks[static_cast<std::size_t>(t)] == 1)
      nc_set_var_chunk_cache(gid_, varid_, 0, 0, 0.75f);
  }

  // The coordinate variable of a dimension: the 1-D variable of the same name over it; for a
  // time dimension also a lone 1-D variable over it named like time (e.g. frame_time).
  std::optional<CoordVar> coordinateOf(int dimid) const {
    const std::string name = nc_.dimName(gid_, dimid);
    for (int g = gid_;;) {
      int varid = -1;
      if (nc_inq_varid(g, name.c_str(), &varid) == NC_NOERR) {
        const std::vector<int> d = nc_.varDims(g, varid);
        if (d.size() == 1 && d[0] == dimid && isNumericType(nc_.varType(g, varid)))
          return CoordVar{g, varid};
      }
      int parent = -1;
      if (nc_inq_grp_parent(g, &parent) != NC_NOERR) break;
      g = parent;
    }
    // The time-like fallback is for time dimensions only (never for a dimension named x or z).
    if (auto r = roleFromName(name); r && *r != Role::kTime) return std::nullopt;
    int nvars = 0;
    nc_.check(nc_inq_nvars(gid_, &nvars), "cannot list variables");
    std::optional<CoordVar> found;
    int hits = 0;
    for (int v = 0; v < nvars; ++v) {
      const std::vector<int> d = nc_.varDims(gid_, v);
      if (d.size() != 1 || d[0] != dimid || !isNumericType(nc_.varType(gid_, v))) continue;
      const std::string vn = lower(nc_.varName(gid_, v));
      const std::string sn = lower(nc_.text(gid_, v, "standard_name").value_or(""));
      const std::string ax = lower(nc_.text(gid_, v, "axis").value_or(""));
      if (vn.find("time") != std::string::npos || sn == "time" || ax == "t") {
        found = CoordVar{gid_, v};
        ++hits;
      }
    }
    if (hits == 1) return found;
    return std::nullopt;
  }

  std::optional<Role> roleOf(int dimid) const {
    const std::string name = nc_.dimName(gid_, dimid);
    const std::optional<CoordVar> cv = coordinateOf(dimid);
    if (cv) {
      if (auto a = nc_.text(cv->gid, cv->varid, "axis")) {
        if (auto r = roleFromAxis(*a)) return r;
      }
    }
    if (auto r = roleFromName(name)) return r;
    if (cv) {
      if (auto s = nc_.text(cv->gid, cv->varid, "standard_name")) {
        if (auto r = roleFromStandardName(*s)) return r;
      }
      if (nc_.text(cv->gid, cv->varid, "positive")) return Role::kZ;  // CF: only vertical axes
      const std::string units = lower(nc_.text(cv->gid, cv->varid, "units").value_or(""));
      if (units.find(" since ") != std::string::npos) return Role::kTime;
      if (auto r = roleFromName(nc_.varName(cv->gid, cv->varid))) return r;
    }
    return std::nullopt;
  }

  bool isCoordinateVariable(int gid, int varid) const {
    const std::vector<int> d = nc_.varDims(gid, varid);
    return d.size() == 1 && nc_.dimName(gid, d[0]) == nc_.varName(gid, varid);
  }

  // A variable that could be the pressure map: numeric, rank 2-4, every dimension recognised
  // (or as many dimensions as explicit roles were given), z and x among them.
  bool isCandidate(int varid, const ReadOptions& options) const {
    if (!isNumericType(nc_.varType(gid_, varid))) return false;
    const std::vector<int> dims = nc_.varDims(gid_, varid);
    if (dims.size() < 2 || dims.size() > 4) return false;
    if (lower(nc_.varName(gid_, varid)) == "sigma_n") return false;
    if (!options.dims.empty()) return dims.size() == options.dims.size();
    bool seen[4] = {false, false, false, false};
    for (int d : dims) {
      const std::optional<Role> r = roleOf(d);
      if (!r || seen[static_cast<int>(*r)]) return false;
      seen[static_cast<int>(*r)] = true;
    }
    return seen[static_cast<int>(Role::kZ)] && seen[static_cast<int>(Role::kX)];
  }

  void locateVariable(const ReadOptions& options) {
    gid_ = ncid_;
    std::string name = options.variable;
    // "group/sub/var" or "/group/var" addresses a variable in a netCDF-4 group.
    const std::size_t slash = name.rfind('/');
    if (slash != std::string::npos) {
      std::string group = name.substr(0, slash);
      if (group.empty() || group[0] != '/') group = "/" + group;
      name = name.substr(slash + 1);
      if (group != "/") {
        int g = -1;
        if (nc_inq_grp_full_ncid(ncid_, group.c_str(), &g) != NC_NOERR)
          throw InputError(path_ + ": no group '" + shortened(group) + "' for variable '" +
                           shortened(options.variable) + "'");
        gid_ = g;
      }
    }
    // A named variable that exists needs no scan; the scan lists the candidates otherwise.
    int varid = -1;
    if (!name.empty() && nc_inq_varid(gid_, name.c_str(), &varid) == NC_NOERR) {
      varid_ = varid;
      variable_ = options.variable;
      if (!isNumericType(nc_.varType(gid_, varid_)))
        throw InputError(path_ + ": variable '" + variable_ + "' is not numeric");
      return;
    }
    int nvars = 0;
    nc_.check(nc_inq_nvars(gid_, &nvars), "cannot list variables");
    std::vector<std::string> names, described, all;
    std::vector<bool> pressureLike;
    std::vector<int> ids;
    for (int v = 0; v < nvars; ++v) {
      all.push_back(nc_.describe(gid_, v));
      if (isCoordinateVariable(gid_, v) || !isCandidate(v, options)) continue;
      ids.push_back(v);
      names.push_back(nc_.varName(gid_, v));
      described.push_back(all.back());
      const std::string sn = nc_.text(gid_, v, "standard_name").value_or("");
      const std::string ln = nc_.text(gid_, v, "long_name").value_or("");
      pressureLike.push_back(containsPressure(names.back()) || containsPressure(sn) ||
                             containsPressure(ln));
    }
    if (!name.empty())
      throw InputError(
          path_ + ": no variable '" + shortened(options.variable) + "'; candidates: " +
          (described.empty() ? "none (variables: " + joinList(all) + ")" : joinList(described)));
    if (ids.empty())
      throw InputError(path_ +
                       ": no variable looks like a pressure map (numeric, 2 to 4 "
                       "dimensions recognised as (time,) z, (y,) x); variables: " +
                       (all.empty() ? std::string("none") : joinList(all)));
    const std::size_t k =
        choosePressureCandidate(names, pressureLike, described, path_, "variable");
    varid_ = ids[k];
    variable_ = names[k];
  }

  void describeDimensions(const ReadOptions& options) {
    const std::string where = path_ + ": variable '" + variable_ + "'";
    const std::vector<int> dimids = nc_.varDims(gid_, varid_);
    checkRoleOptionCount(dimids.size(), options, where);
    std::vector<DimSpec> dims;
    for (std::size_t d = 0; d < dimids.size(); ++d) {
      DimSpec s;
      s.name = nc_.dimName(gid_, dimids[d]);
      s.length = nc_.dimLen(gid_, dimids[d]);
      s.role = options.dims.empty() ? roleOf(dimids[d])
                                    : std::optional(roleFromOption(options.dims[d], where));
      dims.push_back(std::move(s));
    }
    if (dims.size() >= 2 && dims.size() <= 4) {
      for (std::size_t d = 0; d < dims.size(); ++d) {
        if (!dims[d].role || dims[d].length == 0) continue;
        if (auto cv = coordinateOf(dimids[d])) {
          // A variable found by the time-like fallback only serves a time dimension.
          const bool sameName = nc_.varName(cv->gid, cv->varid) == dims[d].name;
          if (sameName || *dims[d].role == Role::kTime) readCoordinate(*cv, *dims[d].role, dims[d]);
        }
      }
    }
    CoordinateAttributes onVariable, global;
    onVariable.periodicText = nc_.text(gid_, varid_, "periodic");
    if (!onVariable.periodicText) onVariable.periodicNumber = nc_.number(gid_, varid_, "periodic");
    global.periodicText = nc_.text(ncid_, NC_GLOBAL, "periodic");
    if (!global.periodicText) global.periodicNumber = nc_.number(ncid_, NC_GLOBAL, "periodic");
    applyMapPeriodic(dims, onVariable, global);
    adopt(FrameLayout(dims, options, where));
    if (layout_->timeDim() >= 0) timeDimid_ = dimids[static_cast<std::size_t>(layout_->timeDim())];
  }

  void readCoordinate(const CoordVar& cv, Role role, DimSpec& spec) {
    const std::string cname = nc_.varName(cv.gid, cv.varid);
    const std::string where =
        path_ + ": variable '" + variable_ + "': coordinate variable '" + cname + "'";
    refuseHugeDimension(spec, where);
    std::vector<double> c(spec.length);
    nc_.check(nc_get_var_double(cv.gid, cv.varid, c.data()),
              "cannot read coordinate variable '" + cname + "'");
    CoordinateAttributes a;
    a.units = nc_.text(cv.gid, cv.varid, "units").value_or("");
    a.positive = nc_.text(cv.gid, cv.varid, "positive").value_or("");
    a.standardName = nc_.text(cv.gid, cv.varid, "standard_name").value_or("");
    a.periodicText = nc_.text(cv.gid, cv.varid, "periodic");
    if (!a.periodicText) a.periodicNumber = nc_.number(cv.gid, cv.varid, "periodic");
    finishCoordinate(role, decoderFor(nc_, cv.gid, cv.varid, false, where), a, where, std::move(c),
                     spec);
  }

  // sigma_n: a variable `sigma_n` (scalar or one value per frame), else an attribute `sigma_n`
  // on the pressure variable, else a global attribute (numbers in Pa, or in `sigma_n_units`; or
  // text such as "2.4 MPa").
  void readSigmaN() {
    if (auto found = findVar(gid_, "sigma_n")) {
      const int g = found->gid;
      const int* v = &found->varid;
      const std::string where = path_ + ": variable 'sigma_n'";
      const std::vector<int> dims = nc_.varDims(g, *v);
      std::size_t n = 1;
      if (dims.size() == 1 && timeDimid_ >= 0 && dims[0] == timeDimid_) {
        n = frameCount_;
      } else if (dims.size() == 1 && nc_.dimLen(g, dims[0]) == 1) {
        n = 1;
      } else if (!dims.empty()) {
        throw InputError(where + " has dimensions " + nc_.describe(g, *v) +
                         "; expected a scalar or one value per frame over the time dimension");
      }
      if (!isNumericType(nc_.varType(g, *v))) throw InputError(where + " is not numeric");
      std::vector<double> s(n);
      nc_.check(nc_get_var_double(g, *v, s.data()), "cannot read variable 'sigma_n'");
      const ValueDecoder dec = decoderFor(nc_, g, *v, true, where);
      for (double& x : s) x = dec.decode(x);
      sigmaN_ = std::move(s);
      return;
    }
    if (attributeSigmaN(varid_, path_ + ": attribute '" + variable_ + ":sigma_n'")) return;
    attributeSigmaN(NC_GLOBAL, path_ + ": global attribute 'sigma_n'");
  }

  bool attributeSigmaN(int varid, const std::string& where) {
    const std::string units = nc_.text(gid_, varid, "sigma_n_units").value_or("");
    if (auto v = sigmaNFromAttribute(nc_.numbers(gid_, varid, "sigma_n"),
                                     nc_.text(gid_, varid, "sigma_n"), units, frameCount_, where)) {
      sigmaN_ = std::move(*v);
      return true;
    }
    return false;
  }

  Nc nc_;
  int ncid_ = -1, gid_ = -1, varid_ = -1;
  int timeDimid_ = -1;
};

}  // namespace

std::unique_ptr<FrameSource> openNetcdf(const std::string& path, const ReadOptions& options) {
  return std::make_unique<NetcdfSource>(path, options);
}

namespace {

// Big-endian reader over the start of a classic file; any overrun sets ok = false.
struct ClassicHeader {
  std::vector<unsigned char> bytes;
  std::size_t pos = 0;
  bool ok = true;

  std::uint64_t get(int width) {
    if (pos + static_cast<std::size_t>(width) > bytes.size()) {
      ok = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < width; ++i) v = (v << 8) | bytes[pos++];
    return v;
  }
  void skip(std::uint64_t n) {
    if (n > bytes.size() - pos) {
      ok = false;
      pos = bytes.size();
      return;
    }
    pos += static_cast<std::size_t>(n);
  }
};

// Sizes from a classic header, saturating at 2^64 - 1 (kBeyond): a CDF5 dimension or record
// count of 2^64 - 1 describes more bytes than 64 bits count, and a wrapped product would make
// the file look long enough.
constexpr std::uint64_t kBeyond = ~0ull;

// n rounded up to a multiple of 4. Saturating: a CDF5 name length of 2^64 - 1 wrapped to 0, the
// header passed, and libnetcdf copied -1 bytes (heap corruption; fuzz_run finding).
std::uint64_t pad4(std::uint64_t n) {
  return n > kBeyond - 3 ? kBeyond : (n + 3) / 4 * 4;
}
std::uint64_t timesSat(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_mul_overflow(a, b, &r) ? kBeyond : r;
}
std::uint64_t plusSat(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? kBeyond : r;
}

int classicTypeSize(std::uint64_t t) {
  switch (t) {
    case NC_BYTE:
    case NC_CHAR:
    case NC_UBYTE:
      return 1;
    case NC_SHORT:
    case NC_USHORT:
      return 2;
    case NC_INT:
    case NC_FLOAT:
    case NC_UINT:
      return 4;
    case NC_DOUBLE:
    case NC_INT64:
    case NC_UINT64:
      return 8;
    default:
      return 0;
  }
}

}  // namespace

void checkClassicSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return;
  const auto fileSize = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  // Headers are small; 16 MiB covers any realistic attribute load.
  const std::size_t keep = static_cast<std::size_t>(std::min<std::uint64_t>(fileSize, 16u << 20));
  ClassicHeader h;
  h.bytes.resize(keep);
  in.read(reinterpret_cast<char*>(h.bytes.data()), static_cast<std::streamsize>(keep));
  if (keep < 4 || h.bytes[0] != 'C' || h.bytes[1] != 'D' || h.bytes[2] != 'F') return;
  const int version = h.bytes[3];
  h.pos = 4;
  const int w = version == 5 ? 8 : 4;    // counts and lengths
  const int off = version == 1 ? 4 : 8;  // begin offsets
  // (The classic formats' "streaming" record count, all ones, is no exception: libnetcdf reads
  // it as that many records, 2^32 - 1 or 2^64 - 1, and the file is checked against it.)
  const std::uint64_t numrecs = h.get(w);
  // A header that runs past the end of the file, or holds impossible values, is corrupt; only
  // judged when the whole file was read (a header beyond 16 MiB is left to netCDF).
  const bool whole = keep == fileSize;
  auto corrupt = [&](const char* why) {
    if (!whole) return;
    throw InputError(path + ": corrupt or truncated netCDF header (" + why + ")");
  };
  if (!h.ok) return corrupt("too short");
  auto skipName = [&] { h.skip(pad4(h.get(w))); };
  auto skipAttrs = [&] {
    const std::uint64_t tag = h.get(4), n = h.get(w);
    if (tag != 0 && tag != 0x0C) h.ok = false;
    if (tag == 0) return;
    for (std::uint64_t a = 0; a < n && h.ok; ++a) {
      skipName();
      const int size = classicTypeSize(h.get(4));
      if (size == 0) h.ok = false;
      const std::uint64_t count = h.get(w);
      if (count > fileSize) h.ok = false;
      h.skip(pad4(count * static_cast<std::uint64_t>(size)));
    }
  };
  std::vector<std::uint64_t> dimLen;
  {
    const std::uint64_t tag = h.get(4), n = h.get(w);
    if ((tag != 0 && tag != 0x0A) || n > fileSize) return corrupt("bad dimension list");
    for (std::uint64_t d = 0; tag != 0 && d < n && h.ok; ++d) {
      skipName();
      dimLen.push_back(h.get(w));
    }
  }
  skipAttrs();
  struct Var {
    bool record;
    std::uint64_t size, begin;
  };
  std::vector<Var> vars;
  {
    const std::uint64_t tag = h.get(4), n = h.get(w);
    if ((tag != 0 && tag != 0x0B) || n > fileSize) return corrupt("bad variable list");
    for (std::uint64_t v = 0; tag != 0 && v < n && h.ok; ++v) {
      skipName();
      const std::uint64_t nd = h.get(w);
      if (nd > 1024) return corrupt("bad variable rank");
      Var var{false, 1, 0};
      for (std::uint64_t d = 0; d < nd && h.ok; ++d) {
        const std::uint64_t id = h.get(w);
        if (id >= dimLen.size()) return corrupt("bad dimension id");
        if (d == 0 && dimLen[id] == 0) {
          var.record = true;
        } else {
          var.size = timesSat(var.size, dimLen[id]);
        }
      }
      skipAttrs();
      const int size = classicTypeSize(h.get(4));
      if (size == 0) return corrupt("bad variable type");
      var.size = timesSat(var.size, static_cast<std::uint64_t>(size));
      h.get(w);  // vsize (may be clipped for huge variables; recomputed above)
      var.begin = h.get(off);
      vars.push_back(var);
    }
  }
  if (!h.ok) return corrupt("header runs past the end of the file");
  std::uint64_t recsize = 0;
  int recordVars = 0;
  for (const Var& v : vars) {
    if (v.record) {
      recsize = plusSat(recsize, pad4(v.size));
      ++recordVars;
    }
  }
  if (recordVars == 1) {
    for (const Var& v : vars) {
      if (v.record) recsize = v.size;
    }
  }
  std::uint64_t end = h.pos;
  for (const Var& v : vars) {
    if (v.record) {
      if (numrecs > 0)
        end = std::max(end, plusSat(plusSat(v.begin, timesSat(numrecs - 1, recsize)), v.size));
    } else {
      end = std::max(end, plusSat(v.begin, v.size));
    }
  }
  if (fileSize < end)
    throw InputError(path + ": truncated netCDF file (" + std::to_string(fileSize) +
                     " bytes; its header describes " +
                     (end == kBeyond ? std::string("2^64 or more") : std::to_string(end)) +
                     " bytes)");
}

}  // namespace liqcrit::io::detail
