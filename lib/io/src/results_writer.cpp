#include "liqcrit/io/results_writer.hpp"

#include <cctype>
#include <cmath>
#include <span>

#include "liqcrit/error.hpp"
#include "liqcrit/io/run_writer.hpp"

namespace liqcrit::io {

namespace {

bool applies(const FieldSpec& s, const Grid& g) {
  return s.rank == 0 || s.rank == g.rank();
}

std::vector<std::string> fieldDims(FieldShape shape, const Grid& g) {
  switch (shape) {
    case FieldShape::kScalar:
      return {"frame"};
    case FieldShape::kRows:
      return {"frame", "z"};
    case FieldShape::kColumns:
      return g.rank() == 3 ? std::vector<std::string>{"frame", "y", "x"}
                           : std::vector<std::string>{"frame", "x"};
    case FieldShape::kIntervals:
      return {"frame", "interval", "bound"};
  }
  return {"frame"};
}

VariableSpec frameVariable(std::string name, std::vector<std::string> dims, std::string units,
                           std::string longName) {
  VariableSpec v;
  v.name = std::move(name);
  v.dims = std::move(dims);
  v.units = std::move(units);
  v.longName = std::move(longName);
  v.attributes.push_back({"coordinates", "time"});
  return v;
}

VariableSpec axisVariable(const std::string& name, const std::string& cfAxis,
                          const std::string& longName) {
  VariableSpec v{name, {name}, VarType::kDouble, "m", longName, "", {{"axis", cfAxis}}, false, {}};
  if (name == "z") v.attributes.emplace_back("positive", "up");
  return v;
}

}  // namespace

std::string flagMeaning(const std::string& category) {
  std::string s;
  for (char c : category)
    s.push_back((std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_');
  return s;
}

std::vector<ResultsVariable> resultsVariables(const Grid& grid,
                                              const std::vector<const Criterion*>& criteria) {
  std::vector<ResultsVariable> out;
  for (std::size_t ci = 0; ci < criteria.size(); ++ci) {
    const Criterion* c = criteria[ci];
    const std::string& n = c->name();
    const auto add = [&](VariableSpec spec, int field, std::vector<int> flags = {}) {
      out.push_back({std::move(spec), ci, field, std::move(flags)});
    };
    add(frameVariable(n + "_best_average", {"frame"}, "Pa", c->longName()), -1);
    add(frameVariable(n + "_margin", {"frame"}, "1", n + ": (best_average - sigma_n) / sigma_n"),
        -2);
    add(frameVariable(n + "_effective_stress", {"frame"}, "Pa", n + ": sigma_n - best_average"),
        -3);
    VariableSpec liq = frameVariable(n + "_liquefied", {"frame"}, "",
                                     n + ": 1 when sigma_n - best_average <= tolerance sigma_n");
    liq.type = VarType::kByte;
    liq.integerFill = -1;
    liq.attributes.push_back({"flag_meanings", "no yes"});
    add(liq, -4, {0, 1});
    const auto& fields = c->fields();
    for (std::size_t fi = 0; fi < fields.size(); ++fi) {
      const FieldSpec& f = fields[fi];
      if (!applies(f, grid)) continue;
      VariableSpec v =
          frameVariable(n + "_" + f.name, fieldDims(f.shape, grid), f.units, n + ": " + f.longName);
      if (f.kind == FieldKind::kInteger) {
        v.type = VarType::kInt;
        v.integerFill = -1;
      } else if (f.kind == FieldKind::kFlag || f.kind == FieldKind::kCategory) {
        v.type = VarType::kByte;
        v.integerFill = -1;
      }
      std::vector<int> values;
      if (f.kind == FieldKind::kFlag) {
        v.attributes.push_back({"flag_meanings", "no yes"});
        values = {0, 1};
      } else if (f.kind == FieldKind::kCategory) {
        std::string meanings;
        for (std::size_t q = 0; q < f.categories.size(); ++q) {
          if (q) meanings.push_back(' ');
          meanings.append(flagMeaning(f.categories[q]));
          values.push_back(static_cast<int>(q));
        }
        v.attributes.push_back({"flag_meanings", meanings});
      }
      add(v, static_cast<int>(fi), values);
    }
  }
  return out;
}

void setCoarseGrainAttributes(RunWriter& w, const std::string& prefix, const CoarseGrain& cg) {
  w.setAttribute(prefix, cg.method());
  if (cg.kind == CoarseGrain::Kind::kLength) w.setAttribute(prefix + "_length", cg.length);
  w.setAttribute(prefix + "_description", cg.describe());
}

ResultsWriter::ResultsWriter(const std::string& path, const Grid& grid,
                             const std::vector<const Criterion*>& criteria,
                             const ResultsWriterOptions& options)
    : w_(std::make_unique<RunWriter>(path, "results")), grid_(grid), criteria_(criteria) {
  RunWriter& w = *w_;
  w.addDimension("frame", 0);
  w.addDimension("z", grid.nz());
  if (grid.rank() == 3) w.addDimension("y", grid.ny());
  w.addDimension("x", grid.nx());
  w.addDimension("interval", intervalSlots(grid));
  w.addDimension("bound", 2);
  const auto axis = [&](const Axis& a, const std::string& name, const std::string& cfAxis,
                        const std::string& longName) {
    w.addVariable(axisVariable(name, cfAxis, longName));
    w.write(name, a.centres);
  };
  axis(grid.z, "z", "Z", "height above the bottom boundary");
  if (grid.rank() == 3) axis(grid.y, "y", "Y", "position along the layer (y)");
  axis(grid.x, "x", "X", "position along the layer (x)");

  VariableSpec index = frameVariable("frame_index", {"frame"}, "", "frame index in the input");
  index.type = VarType::kInt;
  index.integerFill = -1;
  w.addVariable(index);
  VariableSpec time;
  time.name = "time";
  time.dims = {"frame"};
  time.units = "s";
  time.longName = "time of the frame";
  time.attributes = {{"axis", "T"}};
  w.addVariable(time);
  w.addVariable(frameVariable("sigma_n", {"frame"}, "Pa", "applied normal stress"));

  for (const ResultsVariable& v : resultsVariables(grid, criteria)) {
    w.addVariable(v.spec);
    if (!v.flagValues.empty()) w.setVariableAttribute(v.spec.name, "flag_values", v.flagValues);
  }
  w.setAttribute("title", std::string("liqcrit analyze results"));
  w.setAttribute("tolerance", options.tolerance);
  setCoarseGrainAttributes(w, "coarse_grain", options.coarseGrain);
  w.setAttribute("source_file", options.source);
  w.setAttribute("source_variable", options.variable);
  if (!options.history.empty()) w.setAttribute("history", options.history);
  w.sync();
}

ResultsWriter::~ResultsWriter() = default;

void ResultsWriter::close() {
  w_->close();
}

void ResultsWriter::append(const FrameHeader& frame, const std::vector<CriterionRecord>& records) {
  if (records.size() != criteria_.size())
    throw InputError("results: " + std::to_string(records.size()) + " records for " +
                     std::to_string(criteria_.size()) + " criteria");
  RunWriter& w = *w_;
  const std::size_t at = records_;
  const auto one = [&](const std::string& var, double v) { w.writeRecord(var, at, {&v, 1}); };
  one("frame_index", static_cast<double>(frame.index));
  one("time", frame.time ? *frame.time : kMissing);
  one("sigma_n", frame.sigmaN);
  std::vector<double> buf;
  for (std::size_t c = 0; c < criteria_.size(); ++c) {
    const Criterion& cr = *criteria_[c];
    const CriterionRecord& r = records[c];
    const std::string& n = cr.name();
    one(n + "_best_average", r.best);
    one(n + "_margin", r.margin);
    one(n + "_effective_stress", r.effectiveStress);
    one(n + "_liquefied", r.liquefied ? 1.0 : 0.0);
    const auto& specs = cr.fields();
    for (std::size_t s = 0; s < specs.size(); ++s) {
      const FieldSpec& f = specs[s];
      if (!applies(f, grid_)) continue;
      const bool integral = f.kind != FieldKind::kReal;
      buf.assign(fieldSize(f.shape, grid_), integral ? -1.0 : kMissing);
      if (s < r.fields.size()) {
        const std::vector<double>& src = r.fields[s];
        for (std::size_t q = 0; q < buf.size() && q < src.size(); ++q)
          buf[q] = (integral && !std::isfinite(src[q])) ? -1.0 : src[q];
      }
      w.writeRecord(n + "_" + f.name, at, buf);
    }
  }
  ++records_;
  w.sync();
}

}  // namespace liqcrit::io
