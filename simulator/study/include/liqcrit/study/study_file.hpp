// The study file (docs/studies.md): a base scene, fixed overrides and the variants, as lists or
// ranges over scene keys, combined as a product or zipped. Parsed and expanded here; every
// variant's scene is validated before anything runs.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "liqcrit/sim/scene_def.hpp"

namespace liqcrit::study {

struct StudyAxis {
  std::string key;                  // a scene key ("seed", "fluid.permeability")
  std::vector<std::string> values;  // as written ("1:4" expanded to 1, 2, 3, 4)
};

struct StudyDef {
  std::string path;       // the study file
  std::string scenePath;  // [study] scene, resolved against the study file's folder
  std::string sceneText;
  std::string output;  // [study] output, resolved against the study file's folder (default:
                       // the file's stem, in the current folder)
  bool zip = false;    // [study] combine = product | zip
  std::vector<std::string> sets;  // [set] key = value, as --set overrides (paths resolved)
  std::vector<StudyAxis> axes;    // [vary], in file order
};

struct Variant {
  std::size_t index = 0;
  std::vector<std::pair<std::string, std::string>> params;  // one value per axis
  std::vector<std::string> overrides;                       // sets, then the params
  sim::SceneDef scene;
  sim::SceneCost cost;
  std::string label() const;  // "seed=3 fluid.model=grid"
};

// Parses the study file; every problem in one InputError naming the file and the key.
StudyDef parseStudy(const std::string& path);

// The variants (product: the first axis outermost; zip: all axes of one length), each loaded
// and validated; throws one InputError listing every invalid variant with its problems.
std::vector<Variant> expandStudy(const StudyDef& study);

}  // namespace liqcrit::study
