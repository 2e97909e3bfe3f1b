#include "frame_json.hpp"

#include <cmath>
#include <vector>

namespace liqcrit::analysis {

namespace {

void writeJsonValue(io::JsonWriter& js, const FieldSpec& f, double v) {
  if (std::isnan(v)) {
    js.null();
  } else if (f.kind == FieldKind::kInteger) {
    js.value(static_cast<long long>(v));
  } else if (f.kind == FieldKind::kFlag) {
    js.value(v != 0.0);
  } else if (f.kind == FieldKind::kCategory) {
    const auto q = static_cast<std::size_t>(v);
    if (q < f.categories.size())
      js.value(f.categories[q]);
    else
      js.null();
  } else {
    js.value(v);
  }
}

void writeJsonRecord(io::JsonWriter& js, const Grid& g, const Criterion& c,
                     const CriterionRecord& r) {
  js.key(c.name()).beginObject();
  js.key("best_average").value(r.best);
  js.key("margin").value(r.margin);
  js.key("effective_stress").value(r.effectiveStress);
  js.key("liquefied").value(r.liquefied);
  const auto& specs = c.fields();
  for (std::size_t s = 0; s < specs.size() && s < r.fields.size(); ++s) {
    const FieldSpec& f = specs[s];
    if (f.rank != 0 && f.rank != g.rank()) continue;
    const std::vector<double>& v = r.fields[s];
    js.key(f.name);
    if (f.shape == FieldShape::kScalar) {
      writeJsonValue(js, f, v.empty() ? kMissing : v[0]);
    } else if (f.shape == FieldShape::kIntervals) {
      js.beginArray();
      for (std::size_t q = 0; q + 1 < v.size(); q += 2)
        js.array(std::vector<double>{v[q], v[q + 1]});
      js.endArray();
    } else if (f.kind == FieldKind::kReal) {
      js.array(v);
    } else {
      std::vector<int> ints(v.size());
      for (std::size_t q = 0; q < v.size(); ++q)
        ints[q] = std::isnan(v[q]) ? -1 : static_cast<int>(v[q]);
      js.array(ints);
    }
  }
  js.endObject();
}

}  // namespace

void writeJsonFrame(io::JsonWriter& js, const Grid& g, const FrameReport& r) {
  js.beginObject();
  js.key("index").value(r.index);
  js.key("time");
  if (r.time) {
    js.value(*r.time);
  } else {
    js.null();
  }
  js.key("sigma_n").value(r.sigmaN);
  if (const CriterionRecord* m = r.find("p_mean")) js.key("mean").value(m->best);
  if (const CriterionRecord* m = r.find("p_max")) {
    js.key("max").value(m->best);
    js.key("max_at").beginObject();
    js.key("z").value(r.scalar("p_max", "z"));
    if (g.rank() == 3) js.key("y").value(r.scalar("p_max", "y"));
    js.key("x").value(r.scalar("p_max", "x"));
    js.endObject();
  }
  for (std::size_t c = 0; c < r.records.size(); ++c)
    writeJsonRecord(js, g, *r.criteria[c], r.records[c]);
  js.endObject();
}

}  // namespace liqcrit::analysis
