// The summary of a bake as JSON (`-o summary.json`, `--stats-json`): what was baked, how long it
// took, the ambient term the values go with, every setting, and the adaptive and sparse figures.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "bake/bake_scene.h"

namespace obscura {

// `outputs` are the files the bake writes; `build_seconds` is the BVH build's.
nlohmann::json bake_summary(const BakeResult& result, const Scene& scene, double build_seconds,
                            const std::vector<std::string>& outputs);

}  // namespace obscura
