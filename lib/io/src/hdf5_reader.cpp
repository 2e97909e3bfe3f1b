// Plain HDF5 reader (files that are not netCDF-4) through the HDF5 C API and its high-level
// dimension-scale library (H5DS).
//
// Open: find the dataset (by path or the single numeric rank 2-4 dataset), give each dimension a
// role from explicit ReadOptions::dims, an attached dimension scale, a dimension label
// (DIMENSION_LABELS, h5py's `dims[i].label`), a string attribute `dims`, or, for rank 2 with no
// labels at all, (z, x). Frames are read one at a time with a hyperslab selection over a single
// time index; chunked and compressed datasets decompress only the chunks that frame touches.
// HDF5's automatic error printing is switched off: every failure becomes one InputError line.
#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "liqcrit/error.hpp"
#include "liqcrit/io/schema.hpp"
#include "reader_common.hpp"
#include "readers.hpp"

namespace liqcrit::io::detail {
namespace {

void silenceHdf5() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Hid {
 public:
  Hid() = default;
  Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

Hid openObject(hid_t loc, const char* name) {
  return Hid(H5Oopen(loc, name, H5P_DEFAULT), H5Oclose);
}

bool hasAttr(hid_t obj, const char* name) {
  return H5Aexists(obj, name) > 0;
}

// All elements of a string attribute (fixed or variable length); nullopt if absent/not text.
std::optional<std::vector<std::string>> attrStrings(hid_t obj, const char* name) {
  if (!hasAttr(obj, name)) return std::nullopt;
  Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) return std::nullopt;
  Hid type(H5Aget_type(attr.get()), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_STRING) return std::nullopt;
  Hid space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n <= 0) return std::vector<std::string>{};
  std::vector<std::string> out;
  if (H5Tis_variable_str(type.get()) > 0) {
    Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type.get()));
    std::vector<char*> buf(static_cast<std::size_t>(n), nullptr);
    if (H5Aread(attr.get(), mem.get(), buf.data()) < 0) return std::nullopt;
    for (char* s : buf) {
      out.emplace_back(s ? s : "");
      if (s) H5free_memory(s);
    }
  } else {
    const std::size_t size = H5Tget_size(type.get());
    if (size == 0) return std::nullopt;
    Hid mem(H5Tcopy(type.get()), H5Tclose);
    std::vector<char> buf(size * static_cast<std::size_t>(n) + 1, '\0');
    if (H5Aread(attr.get(), mem.get(), buf.data()) < 0) return std::nullopt;
    for (hssize_t i = 0; i < n; ++i) {
      const char* s = buf.data() + static_cast<std::size_t>(i) * size;
      out.emplace_back(s, strnlen(s, size));
    }
  }
  return out;
}

std::optional<std::string> attrText(hid_t obj, const char* name) {
  auto v = attrStrings(obj, name);
  if (!v || v->empty()) return std::nullopt;
  return (*v)[0];
}

std::optional<std::vector<double>> attrNumbers(hid_t obj, const char* name) {
  if (!hasAttr(obj, name)) return std::nullopt;
  Hid attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) return std::nullopt;
  Hid type(H5Aget_type(attr.get()), H5Tclose);
  const H5T_class_t c = H5Tget_class(type.get());
  if (c != H5T_INTEGER && c != H5T_FLOAT) return std::nullopt;
  Hid space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n <= 0) return std::nullopt;
  std::vector<double> v(static_cast<std::size_t>(n));
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, v.data()) < 0) return std::nullopt;
  return v;
}

std::optional<double> attrNumber(hid_t obj, const char* name) {
  auto v = attrNumbers(obj, name);
  if (!v) return std::nullopt;
  return (*v)[0];
}

std::string objectPath(hid_t obj) {
  const ssize_t n = H5Iget_name(obj, nullptr, 0);
  if (n <= 0) return "";
  std::string s(static_cast<std::size_t>(n) + 1, '\0');
  H5Iget_name(obj, s.data(), s.size());
  s.resize(static_cast<std::size_t>(n));
  return s;
}

std::string baseName(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool isNumericDataset(hid_t ds) {
  Hid type(H5Dget_type(ds), H5Tclose);
  const H5T_class_t c = H5Tget_class(type.get());
  return c == H5T_INTEGER || c == H5T_FLOAT;
}

std::vector<hsize_t> extent(hid_t ds) {
  Hid space(H5Dget_space(ds), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

// netCDF-4 stores a dimension without a coordinate variable as a scale whose NAME says so; its
// values are meaningless.
bool isNetcdfPlaceholder(hid_t scale) {
  const std::optional<std::string> n = attrText(scale, "NAME");
  return n && n->rfind("This is a netCDF dimension but not a netCDF variable", 0) == 0;
}

std::string describeDataset(hid_t ds, const std::string& path) {
  const std::vector<hsize_t> e = extent(ds);
  std::string s = path + "[";
  for (std::size_t d = 0; d < e.size(); ++d) {
    if (d) s.push_back('x');
    s.append(std::to_string(static_cast<unsigned long long>(e[d])));
  }
  s.push_back(']');
  return s;
}

struct Candidate {
  std::string path;
  std::string described;
  bool pressureLike = false;
};

struct VisitState {
  std::vector<Candidate> candidates;
  std::vector<std::string> all;  // every dataset, for messages
};

herr_t visitLink(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto* st = static_cast<VisitState*>(data);
  if (info->type != H5L_TYPE_HARD) return 0;  // never follow soft or external links
  Hid obj = openObject(group, name);
  if (!obj.valid() || H5Iget_type(obj.get()) != H5I_DATASET) return 0;
  const std::string path = "/" + std::string(name);
  st->all.push_back(describeDataset(obj.get(), path));
  const std::size_t rank = extent(obj.get()).size();
  if (rank < 2 || rank > 4 || !isNumericDataset(obj.get())) return 0;
  if (H5DSis_scale(obj.get()) > 0) return 0;
  if (lower(baseName(path)) == "sigma_n") return 0;
  Candidate c;
  c.path = path;
  c.described = st->all.back();
  c.pressureLike = containsPressure(baseName(path)) ||
                   containsPressure(attrText(obj.get(), "long_name").value_or("")) ||
                   containsPressure(attrText(obj.get(), "standard_name").value_or(""));
  st->candidates.push_back(std::move(c));
  return 0;
}

herr_t firstScale(hid_t, unsigned, hid_t scale, void* data) {
  *static_cast<hid_t*>(data) = H5Oopen(scale, ".", H5P_DEFAULT);
  return 1;  // stop at the first scale
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',' || c == ' ' || c == ';' || c == '\t' || c == '(' || c == ')') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

class Hdf5Source final : public LayoutSource {
 public:
  Hdf5Source(const std::string& path, const ReadOptions& options) {
    path_ = path;
    format_ = "hdf5";
    silenceHdf5();
    file_ = Hid(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file_.valid())
      throw InputError(path + ": cannot open as HDF5 (truncated or corrupt file?)");
    checkReadableSchema(path, attrText(file_.get(), "liqcrit_schema"),
                        attrNumber(file_.get(), "liqcrit_schema_version"));
    locateDataset(options);
    const std::string where = path_ + ": dataset '" + variable_ + "'";
    checkFilters(where);
    describeDimensions(options, where);
    readDecoder(where);
    settlePressureUnits(decoder_, options.units, where, warnings_);
    pressureUnits_ = options.units.value_or(decoder_.unitsText.value_or(""));
    unitFactor_ = decoder_.unitFactor;
    readSigmaN();
    space_ = Hid(H5Dget_space(ds_.get()), H5Sclose);
  }

 protected:
  void readRaw(const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
               std::vector<double>& raw) override {
    std::vector<hsize_t> s(start.begin(), start.end()), c(count.begin(), count.end());
    const std::string what =
        path_ + ": dataset '" + variable_ + "': cannot read frame " +
        std::to_string(layout_->timeDim() >= 0 ? start[static_cast<std::size_t>(layout_->timeDim())]
                                               : 0);
    if (H5Sselect_hyperslab(space_.get(), H5S_SELECT_SET, s.data(), nullptr, c.data(), nullptr) < 0)
      throw InputError(what + " (bad selection)");
    Hid mem(H5Screate_simple(static_cast<int>(c.size()), c.data(), nullptr), H5Sclose);
    if (H5Dread(ds_.get(), H5T_NATIVE_DOUBLE, mem.get(), space_.get(), H5P_DEFAULT, raw.data()) < 0)
      throw InputError(what + " (truncated or corrupt data?)");
  }

 private:
  void locateDataset(const ReadOptions& options) {
    VisitState st;
    H5Lvisit(file_.get(), H5_INDEX_NAME, H5_ITER_INC, visitLink, &st);
    std::vector<std::string> described;
    for (const auto& c : st.candidates) described.push_back(c.described);
    if (!options.variable.empty()) {
      std::string p = options.variable;
      if (p[0] != '/') p = "/" + p;
      if (H5LTpath_valid(file_.get(), p.c_str(), 1) <= 0)
        throw InputError(
            path_ + ": no dataset '" + shortened(options.variable) + "'; candidates: " +
            (described.empty() ? "none (datasets: " +
                                     (st.all.empty() ? std::string("none") : joinList(st.all)) + ")"
                               : joinList(described)));
      variable_ = p;
    } else {
      if (st.candidates.empty())
        throw InputError(path_ +
                         ": no dataset looks like a pressure map (numeric, 2 to 4 "
                         "dimensions); datasets: " +
                         (st.all.empty() ? std::string("none") : joinList(st.all)));
      std::vector<std::string> names;
      std::vector<bool> pl;
      for (const auto& c : st.candidates) {
        names.push_back(c.path);
        pl.push_back(c.pressureLike);
      }
      variable_ =
          st.candidates[choosePressureCandidate(names, pl, described, path_, "dataset")].path;
    }
    Hid obj = openObject(file_.get(), variable_.c_str());
    if (!obj.valid() || H5Iget_type(obj.get()) != H5I_DATASET)
      throw InputError(path_ + ": '" + variable_ + "' is not a dataset");
    obj.reset();
    // A chunk cache that holds at least two chunks: a chunk spanning several frames is then
    // decompressed once for all of them, not once per frame.
    Hid dapl(H5Pcreate(H5P_DATASET_ACCESS), H5Pclose);
    {
      Hid probe(H5Dopen2(file_.get(), variable_.c_str(), H5P_DEFAULT), H5Dclose);
      Hid dcpl(H5Dget_create_plist(probe.get()), H5Pclose);
      if (H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
        std::vector<hsize_t> chunk(extent(probe.get()).size());
        H5Pget_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
        hsize_t bytes = sizeof(double);
        for (hsize_t c : chunk) bytes *= c;
        const std::size_t cache =
            static_cast<std::size_t>(std::clamp<hsize_t>(2 * bytes, 1u << 20, 256u << 20));
        H5Pset_chunk_cache(dapl.get(), 1021, cache, 0.75);
      }
    }
    ds_ = Hid(H5Dopen2(file_.get(), variable_.c_str(), dapl.get()), H5Dclose);
    if (!ds_.valid()) throw InputError(path_ + ": cannot open dataset '" + variable_ + "'");
    if (!isNumericDataset(ds_.get()))
      throw InputError(path_ + ": dataset '" + variable_ + "' is not numeric");
  }

  void checkFilters(const std::string& where) {
    Hid dcpl(H5Dget_create_plist(ds_.get()), H5Pclose);
    const int n = H5Pget_nfilters(dcpl.get());
    for (int i = 0; i < n; ++i) {
      unsigned flags = 0, config = 0;
      std::size_t nelem = 0;
      char name[256] = {};
      const H5Z_filter_t id = H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags, &nelem,
                                             nullptr, sizeof name, name, &config);
      if (id >= 0 && H5Zfilter_avail(id) <= 0)
        throw InputError(where + " is compressed with HDF5 filter " + std::to_string(id) +
                         (name[0] ? std::string(" (") + name + ")" : std::string()) +
                         ", which this HDF5 library does not provide (rewrite it with gzip)");
    }
  }

  void describeDimensions(const ReadOptions& options, const std::string& where) {
    const std::vector<hsize_t> e = extent(ds_.get());
    const std::size_t rank = e.size();
    if (rank < 2 || rank > 4)
      throw InputError(where + " has rank " + std::to_string(rank) +
                       "; a pressure map needs 2 to 4 dimensions ((time,) z, (y,) x)");
    checkRoleOptionCount(rank, options, where);
    const std::optional<std::vector<std::string>> dimsAttr = [&] {
      for (const char* a : {"dims", "dimensions", "DIMENSIONS"}) {
        if (auto v = attrStrings(ds_.get(), a)) {
          std::vector<std::string> parts;
          for (const auto& s : *v) {
            for (auto& p : splitList(s)) parts.push_back(p);
          }
          return std::optional(parts);
        }
      }
      return std::optional<std::vector<std::string>>();
    }();
    if (dimsAttr && options.dims.empty() && dimsAttr->size() != rank)
      throw InputError(where + ": attribute 'dims' lists " + std::to_string(dimsAttr->size()) +
                       " dimensions (" + joinList(*dimsAttr) + ") for rank " +
                       std::to_string(rank));

    const std::optional<std::vector<std::string>> labels =
        attrStrings(ds_.get(), "DIMENSION_LABELS");
    std::vector<DimSpec> dims(rank);
    std::vector<Hid> scales(rank);
    std::vector<bool> generatedName(rank, false);
    bool anyLabel = false;
    for (std::size_t d = 0; d < rank; ++d) {
      DimSpec& s = dims[d];
      s.length = static_cast<std::size_t>(e[d]);
      const unsigned ud = static_cast<unsigned>(d);
      // Attached scale.
      if (H5DSget_num_scales(ds_.get(), ud) > 0) {
        hid_t sc = -1;
        H5DSiterate_scales(ds_.get(), ud, nullptr, firstScale, &sc);
        if (sc >= 0) {
          scales[d] = Hid(sc, H5Oclose);
          std::string name;
          if (!isNetcdfPlaceholder(sc)) name = attrText(sc, "NAME").value_or("");
          if (name.empty()) name = baseName(objectPath(sc));
          s.name = name;
          if (auto a = attrText(sc, "axis")) s.role = roleFromAxis(*a);
          if (!s.role) s.role = roleFromName(name);
          if (!s.role) s.role = roleFromName(baseName(objectPath(sc)));
          if (!s.role) {
            if (auto sn = attrText(sc, "standard_name")) s.role = roleFromStandardName(*sn);
          }
          anyLabel = true;
        }
      }
      // Dimension label: the DIMENSION_LABELS attribute (what H5DSset_label and h5py's
      // dims[i].label write), read directly rather than through H5DSget_label, which
      // mishandles a damaged attribute in HDF5 1.10.
      if (!s.role && labels && labels->size() == rank && !(*labels)[d].empty()) {
        if (s.name.empty()) s.name = (*labels)[d];
        s.role = roleFromName((*labels)[d]);
        anyLabel = true;
      }
      if (!s.role && dimsAttr) {
        if (s.name.empty()) s.name = (*dimsAttr)[d];
        s.role = roleFromName((*dimsAttr)[d]);
        anyLabel = true;
      }
      if (s.name.empty()) {
        s.name = "dim" + std::to_string(d);
        generatedName[d] = true;
      }
    }
    if (!options.dims.empty()) {
      for (std::size_t d = 0; d < rank; ++d) dims[d].role = roleFromOption(options.dims[d], where);
    } else if (!anyLabel) {
      if (rank == 2) {
        // Documented default: an unlabelled 2-D array is [z][x], row 0 at the bottom.
        dims[0].role = Role::kZ;
        dims[1].role = Role::kX;
      } else {
        throw InputError(where + " has " + std::to_string(rank) +
                         " unlabelled dimensions; label them (dimension scales or "
                         "DIMENSION_LABELS) or pass the roles with --dims, e.g. time,z,x");
      }
    }
    // Coordinates: the attached scale, else a 1-D sibling dataset named like the dimension.
    const std::string parent = variable_.substr(0, variable_.rfind('/') + 1);
    for (std::size_t d = 0; d < rank; ++d) {
      DimSpec& s = dims[d];
      if (!s.role || s.length == 0) continue;
      Hid coord;
      if (scales[d].valid() && !isNetcdfPlaceholder(scales[d].get())) {
        coord = openObject(scales[d].get(), ".");
      } else if (!generatedName[d]) {
        const std::string sibling = parent + s.name;
        if (sibling != variable_ && H5LTpath_valid(file_.get(), sibling.c_str(), 1) > 0)
          coord = openObject(file_.get(), sibling.c_str());
      }
      if (!coord.valid() || H5Iget_type(coord.get()) != H5I_DATASET) continue;
      const std::vector<hsize_t> ce = extent(coord.get());
      if (ce.size() != 1 || ce[0] != s.length || !isNumericDataset(coord.get())) continue;
      readCoordinate(coord.get(), *s.role, s);
    }
    CoordinateAttributes onDataset, root;
    onDataset.periodicText = attrText(ds_.get(), "periodic");
    if (!onDataset.periodicText) onDataset.periodicNumber = attrNumber(ds_.get(), "periodic");
    root.periodicText = attrText(file_.get(), "periodic");
    if (!root.periodicText) root.periodicNumber = attrNumber(file_.get(), "periodic");
    applyMapPeriodic(dims, onDataset, root);
    adopt(FrameLayout(dims, options, where));
  }

  void readCoordinate(hid_t coord, Role role, DimSpec& spec) {
    const std::string where =
        path_ + ": dataset '" + variable_ + "': coordinate dataset '" + objectPath(coord) + "'";
    refuseHugeDimension(spec, where);
    std::vector<double> c(spec.length);
    if (H5Dread(coord, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.data()) < 0)
      throw InputError(where + ": cannot read it (truncated or corrupt?)");
    CoordinateAttributes a;
    a.units = attrText(coord, "units").value_or("");
    a.positive = attrText(coord, "positive").value_or("");
    a.standardName = attrText(coord, "standard_name").value_or("");
    a.periodicText = attrText(coord, "periodic");
    if (!a.periodicText) a.periodicNumber = attrNumber(coord, "periodic");
    finishCoordinate(role, decoderOf(coord, false, where), a, where, std::move(c), spec);
  }

  static ValueDecoder decoderOf(hid_t obj, bool withUnits, const std::string& where) {
    ValueDecoder dec;
    if (auto f = attrNumbers(obj, "_FillValue")) dec.missing.push_back((*f)[0]);
    readCfDecoding([obj](const char* name) { return attrNumbers(obj, name); },
                   [obj](const char* name) { return attrText(obj, name); }, withUnits, where, dec);
    return dec;
  }

  void readDecoder(const std::string& where) { decoder_ = decoderOf(ds_.get(), false, where); }

  // sigma_n: a dataset `sigma_n` beside the map or at the root (scalar or one per frame), else
  // an attribute `sigma_n` on the map dataset, else on the root group.
  void readSigmaN() {
    const std::string parent = variable_.substr(0, variable_.rfind('/') + 1);
    const std::vector<std::string> sigmaPaths = {parent + "sigma_n", "/sigma_n"};
    for (const std::string& p : sigmaPaths) {
      if (H5LTpath_valid(file_.get(), p.c_str(), 1) <= 0) continue;
      Hid obj = openObject(file_.get(), p.c_str());
      if (!obj.valid() || H5Iget_type(obj.get()) != H5I_DATASET) continue;
      const std::string where = path_ + ": dataset '" + p + "'";
      const std::vector<hsize_t> e = extent(obj.get());
      std::size_t n = 1;
      for (hsize_t x : e) n *= static_cast<std::size_t>(x);
      if (!isNumericDataset(obj.get()) || e.size() > 1 || (n != 1 && n != frameCount_))
        throw InputError(where + " must be a number or one number per frame (" +
                         std::to_string(frameCount_) + ")");
      std::vector<double> s(n);
      if (H5Dread(obj.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0)
        throw InputError(where + ": cannot read it");
      const ValueDecoder dec = decoderOf(obj.get(), true, where);
      for (double& x : s) x = dec.decode(x);
      sigmaN_ = std::move(s);
      return;
    }
    if (attributeSigmaN(ds_.get(), path_ + ": attribute '" + variable_ + ":sigma_n'")) return;
    Hid root = openObject(file_.get(), "/");
    attributeSigmaN(root.get(), path_ + ": root attribute 'sigma_n'");
  }

  bool attributeSigmaN(hid_t obj, const std::string& where) {
    const std::string units = attrText(obj, "sigma_n_units").value_or("");
    if (auto v = sigmaNFromAttribute(attrNumbers(obj, "sigma_n"), attrText(obj, "sigma_n"), units,
                                     frameCount_, where)) {
      sigmaN_ = std::move(*v);
      return true;
    }
    return false;
  }

  Hid file_, ds_, space_;
};

}  // namespace

std::unique_ptr<FrameSource> openHdf5(const std::string& path, const ReadOptions& options) {
  return std::make_unique<Hdf5Source>(path, options);
}

namespace {

struct NcMarkerState {
  bool found = false;
};

herr_t findNcMarker(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto* st = static_cast<NcMarkerState*>(data);
  if (info->type != H5L_TYPE_HARD) return 0;
  Hid obj = openObject(group, name);
  if (!obj.valid()) return 0;
  if (hasAttr(obj.get(), "_Netcdf4Dimid") || hasAttr(obj.get(), "_Netcdf4Coordinates") ||
      isNetcdfPlaceholder(obj.get())) {
    st->found = true;
    return 1;
  }
  return 0;
}

// Data that lives outside the file: external raw storage, virtual datasets, external and
// user-defined links. A reader that followed them would open files the user never named (a
// crafted file could make `analyze` print the bytes of any local file), so they are refused.
struct OutsideState {
  std::string what;  // empty: nothing found
};

herr_t findOutsideData(hid_t group, const char* name, const H5L_info_t* info, void* data) {
  auto* st = static_cast<OutsideState*>(data);
  if (info->type == H5L_TYPE_EXTERNAL) {
    st->what = std::string("'/") + name + "' is an external link to another file";
    return 1;
  }
  if (info->type != H5L_TYPE_HARD && info->type != H5L_TYPE_SOFT) {
    st->what = std::string("'/") + name + "' is a user-defined link";
    return 1;
  }
  if (info->type != H5L_TYPE_HARD) return 0;
  H5O_info_t oi;
  if (H5Oget_info_by_name(group, name, &oi, H5P_DEFAULT) < 0 || oi.type != H5O_TYPE_DATASET)
    return 0;
  Hid ds(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) return 0;
  Hid dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
  if (!dcpl.valid()) return 0;
  if (H5Pget_layout(dcpl.get()) == H5D_VIRTUAL) {
    st->what =
        std::string("dataset '/") + name + "' is a virtual dataset (its data is in other files)";
    return 1;
  }
  if (H5Pget_external_count(dcpl.get()) > 0) {
    st->what = std::string("dataset '/") + name + "' keeps its raw data in external files";
    return 1;
  }
  return 0;
}

}  // namespace

void prepareHdf5() {
  // No HDF5 atexit handler: after a failed write (a full disk) its clean-up at exit crashes
  // inside libhdf5; liqcrit closes every file it writes itself.
  H5dont_atexit();
  silenceHdf5();
}

namespace {

Hid openForChecks(const std::string& path) {
  silenceHdf5();
  Hid file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid())
    throw InputError(path + ": cannot open as HDF5 or netCDF-4 (truncated or corrupt file?)");
  return file;
}

void refuseOutsideDataIn(hid_t file, const std::string& path) {
  OutsideState st;
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, findOutsideData, &st);
  if (!st.what.empty())
    throw InputError(path + ": " + st.what + "; liqcrit reads only data stored in the file itself");
}

}  // namespace

void refuseOutsideData(const std::string& path) {
  const Hid file = openForChecks(path);
  refuseOutsideDataIn(file.get(), path);
}

namespace {

bool hasNetcdf4Metadata(hid_t file) {
  Hid root = openObject(file, "/");
  if (root.valid() && (hasAttr(root.get(), "_NCProperties") || hasAttr(root.get(), "_nc3_strict")))
    return true;
  NcMarkerState st;
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, findNcMarker, &st);
  return st.found;
}

}  // namespace

bool isNetcdf4(const std::string& path) {
  // One open for both checks (each HDF5 open of a file costs its metadata reads again).
  const Hid file = openForChecks(path);
  refuseOutsideDataIn(file.get(), path);
  return hasNetcdf4Metadata(file.get());
}

CheckedHdf5 checkHdf5(const std::string& path) {
  Hid file = openForChecks(path);
  refuseOutsideDataIn(file.get(), path);
  CheckedHdf5 c;
  c.netcdf4 = hasNetcdf4Metadata(file.get());
  c.file = std::make_shared<Hid>(std::move(file));
  return c;
}

}  // namespace liqcrit::io::detail
