// Colours and vectors as JSON arrays, the one spelling every settings writer and report uses.
#pragma once

#include <nlohmann/json.hpp>

#include "core/rgb.h"
#include "core/vec.h"

namespace obscura {

inline nlohmann::json to_json_array(Rgb c) { return nlohmann::json::array({c.r, c.g, c.b}); }
inline nlohmann::json to_json_array(Vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace obscura
