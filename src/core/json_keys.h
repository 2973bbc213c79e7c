// Strict reading of JSON settings objects: unknown keys are errors naming the key path and the
// closest known key, so a misspelling never silently falls back to a default.
#pragma once

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <vector>

namespace obscura {

// Throws InputError(file, "key <path>/<key>", ...) for the first key of `object` not in `known`,
// or if `object` is not a JSON object.
void check_known_keys(const nlohmann::json& object, const std::string& path, std::initializer_list<const char*> known,
                      const std::string& file);
// The same for a key list built at run time (a table's keys).
void check_known_keys(const nlohmann::json& object, const std::string& path, const std::vector<std::string>& known,
                      const std::string& file);

// Edit distance, for "did you mean" suggestions.
size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace obscura
