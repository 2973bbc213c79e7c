// "out/A.PNG" -> ".png": every file format (scenes, meshes, images, bake outputs) is chosen by its
// extension without regard to case, so this is the one place that lowers it.
#pragma once

#include <cctype>
#include <filesystem>
#include <string>

namespace obscura {

inline std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace obscura
