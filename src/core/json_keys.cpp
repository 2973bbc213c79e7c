#include "core/json_keys.h"

#include <algorithm>
#include <vector>

#include "core/error.h"

namespace obscura {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

namespace {

template <typename Keys>
void check_keys(const nlohmann::json& object, const std::string& path, const Keys& known, const std::string& file) {
  if (!object.is_object()) throw InputError(file, "key " + (path.empty() ? "/" : path), "expected an object");
  for (const auto& item : object.items()) {
    bool found = false;
    for (const auto& k : known) found = found || item.key() == k;
    if (found) continue;
    std::string list, best;
    size_t best_distance = 3;  // suggest only close matches
    for (const auto& k : known) {
      list += std::string(list.empty() ? "" : ", ") + k;
      const size_t d = edit_distance(item.key(), k);
      if (d < best_distance) best_distance = d, best = k;
    }
    throw InputError(file, "key " + path + "/" + item.key(),
                     "unknown key '" + item.key() + "'" + (best.empty() ? "" : " (did you mean '" + best + "'?)") +
                         "; expected one of: " + list);
  }
}

}  // namespace

void check_known_keys(const nlohmann::json& object, const std::string& path, std::initializer_list<const char*> known,
                      const std::string& file) {
  check_keys(object, path, known, file);
}

void check_known_keys(const nlohmann::json& object, const std::string& path, const std::vector<std::string>& known,
                      const std::string& file) {
  check_keys(object, path, known, file);
}

}  // namespace obscura
