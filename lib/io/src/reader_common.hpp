// Shared pieces of the netCDF and HDF5 readers (internal to liqcrit::io).
//
// Both formats are reduced to the same description: a numeric array whose dimensions each have a
// role (time, z, y, x), a length and perhaps coordinates, plus the attributes that turn stored
// numbers into Pa. From that, `FrameLayout` builds the Grid (checking coordinates, flipping
// decreasing axes) and scatters one stored frame into the [z][y][x] order the core expects.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "liqcrit/field.hpp"
#include "liqcrit/io/frames.hpp"

namespace liqcrit::io::detail {

enum class Role { kTime, kZ, kY, kX };

const char* roleName(Role r);
std::string lower(std::string_view s);
std::string trim(std::string_view s);
// `s` for a message: at most 40 characters ("..." marks a cut).
std::string shortText(const std::string& s);
// "yes"/"true"/"1" and "no"/"false"/"0" (any case, surrounding space ignored); nothing else.
std::optional<bool> parseYesNo(std::string_view s);
bool containsPressure(std::string_view s);

// Role from a dimension (or coordinate variable) name: x/y/z/time and the aliases in docs/io.md.
std::optional<Role> roleFromName(std::string_view name);
// Role from a CF `axis` attribute (X, Y, Z, T).
std::optional<Role> roleFromAxis(std::string_view axis);
// Role from a CF `standard_name`.
std::optional<Role> roleFromStandardName(std::string_view standardName);
// Roles given by the user (ReadOptions::dims): "time"/"t", "z", "y", "x". Throws for others.
Role roleFromOption(const std::string& s, const std::string& where);
// --dims, when given, names one role per stored dimension: refuses another count.
void checkRoleOptionCount(std::size_t rank, const ReadOptions& options, const std::string& where);

// Metres per unit of a length `units` string (m, mm, cm, km, um; empty = m). Throws otherwise.
double lengthUnitFactor(const std::string& units, const std::string& where);
// Seconds per unit of a time `units` string (s, ms, min, h, d; "<unit> since <date>" gives the
// offsets from that date; empty = s). Throws otherwise.
double timeUnitFactor(const std::string& units, const std::string& where);
// A pressure given as text ("2.4e6", "2.4 MPa"); throws if it is not a number with a pressure
// unit.
double parsePressureText(const std::string& text, const std::string& where);
// sigma_n from an attribute pair as either format reads it: numeric values (one, or one per
// frame) or a text value, with an optional `sigma_n_units` text. Returns the values in Pa, or
// nothing when neither form is present; throws naming `where` for a wrong count or bad unit.
std::optional<std::vector<double>> sigmaNFromAttribute(std::optional<std::vector<double>> numbers,
                                                       const std::optional<std::string>& text,
                                                       const std::string& units,
                                                       std::size_t frameCount,
                                                       const std::string& where);

// One dimension of the stored array as the format reader found it.
struct DimSpec {
  std::string name;
  std::optional<Role> role;
  std::size_t length = 0;
  std::optional<std::vector<double>> coords;  // already in m (or s for time)
  std::optional<bool> periodic;               // from a `periodic` attribute on the coordinate
};

// The most cells one frame may have: a frame costs about 32 bytes a cell (the stored values,
// the decoded frame, the criteria's workspaces), so a 32nd of the physical memory, and never
// above 2^31 cells.
std::size_t maxFrameCells();
// A small or damaged file can declare a dimension of 2^64 - 1: one longer than maxFrameCells()
// (an axis, or a time series with one value a frame) is refused, naming it, before anything of
// its length is allocated.
void refuseHugeDimension(const DimSpec& spec, const std::string& where);

// Turns stored numbers into Pa: missing markers, valid range, packing and units (CF rules:
// markers and the valid range are compared against the stored, packed value).
struct ValueDecoder {
  std::vector<double> missing;  // _FillValue and missing_value, as stored
  std::optional<double> validMin, validMax;
  double scale = 1.0, offset = 0.0;      // scale_factor, add_offset
  double unitFactor = 1.0;               // Pa per unit
  int unsignedBits = 0;                  // _Unsigned = "true" on a signed integer type: its width
  std::optional<std::string> unitsText;  // the `units` attribute as stored (nullopt: none)

  double decode(double raw) const;
  // True when decode() is only the scale, offset and unit factor, the finiteness check and at
  // most two missing markers that a number can equal (no valid range, no unsigned
  // reinterpretation): the case decodeInPlace() runs as one loop without branches.
  bool branchFree() const;
};

// Reads one attribute of the variable being decoded: its numbers, or its text.
using AttributeNumbers = std::function<std::optional<std::vector<double>>(const char* name)>;
using AttributeText = std::function<std::optional<std::string>(const char* name)>;

// The CF decoding attributes every reader honours, into dec: missing_value, valid_range /
// valid_min / valid_max, scale_factor, add_offset and, withUnits, the pressure units. (_FillValue
// and format-specific ones such as netCDF's _Unsigned are the reader's.)
void readCfDecoding(const AttributeNumbers& numbers, const AttributeText& text, bool withUnits,
                    const std::string& where, ValueDecoder& dec);

// The units of the pressure map itself, into dec.unitFactor: the --units override, else the
// file's `units` (dec.unitsText), else Pa with a warning (pushed to `warnings`) naming `where`.
void settlePressureUnits(ValueDecoder& dec, const std::optional<std::string>& override,
                         const std::string& where, std::vector<std::string>& warnings);
// The attributes of a coordinate variable that finishCoordinate reads.
struct CoordinateAttributes {
  std::string units, positive;
  std::string standardName;  // CF standard_name (a z named depth without `positive` is down)
  std::optional<std::string> periodicText;  // `periodic` as text ("yes", "true", "1", ...)
  std::optional<double> periodicNumber;     // or as a number (non-zero: periodic)
};

// Stores the raw values `c` of the coordinate of a dimension with `role` into spec: decoded,
// in m (or s for time), negated for CF positive="down" on z (the layout then flips the axis so
// that the bottom comes first); on x and y also the `periodic` attribute.
void finishCoordinate(Role role, const ValueDecoder& decoder, const CoordinateAttributes& a,
                      const std::string& where, std::vector<double> c, DimSpec& spec);

// The whole map's `periodic` attribute (on the pressure variable, else global; text such as
// "yes"/"no" or a number, non-zero: periodic) given to the x and y dimensions whose coordinate
// states none. Without any, the layout makes x and y non-periodic (docs/io.md "Periodicity").
void applyMapPeriodic(std::vector<DimSpec>& dims, const CoordinateAttributes& variable,
                      const CoordinateAttributes& global);

// Where each stored dimension goes in the frame, and the grid it describes.
class FrameLayout {
 public:
  // Checks roles (every dimension has one, set by the reader from --dims or the file; unique;
  // z and x present; time optional and only with rank > 2), lengths
  // (non-zero) and coordinates (finite, strictly monotone). Decreasing spatial coordinates are
  // flipped so that index 0 is the smallest coordinate (z: the bottom). `where` starts every
  // message ("file: variable 'p'").
  FrameLayout(const std::vector<DimSpec>& dims, const ReadOptions& options,
              const std::string& where);

  const Grid& grid() const { return grid_; }
  std::size_t frameCount() const { return frameCount_; }
  int timeDim() const { return timeDim_; }  // index of the time dimension, -1 if none
  const std::vector<double>& times() const { return times_; }
  std::size_t rank() const { return lengths_.size(); }

  // Hyperslab of frame `index` in stored dimension order.
  std::vector<std::size_t> start(std::size_t index) const;
  std::vector<std::size_t> count() const;
  // Scatters one stored frame (count() values in stored order) into [z][y][x] and decodes it.
  // The reference for the in-place path below.
  void scatter(const double* raw, const ValueDecoder& decoder, std::vector<double>& out) const;
  // True when the stored order of one frame already is [z][y][x] (no transposed or flipped
  // dimension): scatter() is then the identity and a frame can be read straight into its
  // output and decoded there (one buffer instead of two; on a 1024 x 1024 map 8 MB less memory
  // touched, which a one-shot run pays as page faults).
  bool storedInOutputOrder() const { return identity_; }
  // Decodes values in place: the same result as scatter() when storedInOutputOrder().
  static void decodeInPlace(const ValueDecoder& decoder, std::vector<double>& values);

 private:
  Grid grid_;
  std::size_t frameCount_ = 1;
  int timeDim_ = -1;
  std::vector<double> times_;
  std::vector<std::size_t> lengths_;
  std::vector<std::ptrdiff_t> outStride_;  // per stored dim; 0 for time
  std::ptrdiff_t outBase_ = 0;             // output offset of stored index (0, 0, ...)
  bool identity_ = false;                  // scatter() maps stored index c to output index c
};

// A frame source whose frames come from a FrameLayout plus a format-specific hyperslab read.
class LayoutSource : public FrameSource {
 public:
  Frame read(std::size_t index) override;

 protected:
  // Reads the hyperslab (start, count) as doubles into `raw` (resized by the caller).
  virtual void readRaw(const std::vector<std::size_t>& start, const std::vector<std::size_t>& count,
                       std::vector<double>& raw) = 0;
  // Fills grid_, frameCount_, times_ from the layout.
  void adopt(FrameLayout layout);

  std::optional<FrameLayout> layout_;
  ValueDecoder decoder_;
  std::vector<double> raw_;  // reused between frames
};

// Chooses the variable among candidates: the only one, else the only pressure-like one; throws
// naming all candidates otherwise. `described` are "name(dims)" strings for the message.
std::size_t choosePressureCandidate(const std::vector<std::string>& names,
                                    const std::vector<bool>& pressureLike,
                                    const std::vector<std::string>& described,
                                    const std::string& path, const std::string& kind);

std::string joinList(const std::vector<std::string>& items);

}  // namespace liqcrit::io::detail
