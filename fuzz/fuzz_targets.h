// The fuzzed entry points, one per file reader, shared by the libFuzzer harnesses (fuzz/*.cpp) and
// the regression test that replays fuzz/corpus and fuzz/regressions (tests/fuzz). Each runs one
// reader on arbitrary bytes and swallows InputError, the documented answer to bad input; any other
// exception escapes, and the harness (std::terminate) or the test reports it as a bug.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "image/image_io.h"
#include "image/texture.h"
#include "scene/mesh_import.h"
#include "scene/scene_json.h"

#ifndef OBSCURA_FUZZ_DIR
#error "OBSCURA_FUZZ_DIR must name the fuzz/ source folder"
#endif

namespace obscura::fuzz {

// A per-process scratch folder for the readers that take a path, removed at exit.
class ScratchDir {
 public:
  ScratchDir()
      : path_(std::filesystem::temp_directory_path() / ("obscura_fuzz_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  // Replaces the file `name` in the folder with `bytes` and returns its path.
  std::string write(const std::string& name, std::string_view bytes) const {
    const std::filesystem::path p = path_ / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p.string();
  }
  void remove(const std::string& name) const {
    std::error_code ec;
    std::filesystem::remove(path_ / name, ec);
  }

 private:
  std::filesystem::path path_;
};

inline const ScratchDir& scratch() {
  static const ScratchDir dir;
  return dir;
}

// Relative file names in fuzzed scenes resolve against fuzz/scene_files (a mesh, its MTL, a PNG).
inline std::string scene_files_dir() { return std::string(OBSCURA_FUZZ_DIR) + "/scene_files"; }

inline void scene_json(const uint8_t* data, size_t size) {
  try {
    parse_scene_json_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", scene_files_dir());
  } catch (const InputError&) {
  }
}

// The first byte picks the format ('o' OBJ, 'p' PLY, 'g' glTF, 'b' GLB; any other byte modulo 4);
// the rest is the file. For OBJ, text after a line "#mtl" becomes fuzz.mtl next to it (seeds say
// "mtllib fuzz.mtl").
inline void mesh_import(const uint8_t* data, size_t size) {
  if (size == 0) return;
  static const char* const extensions[] = {".obj", ".ply", ".gltf", ".glb"};
  size_t format = data[0] % 4;
  switch (data[0]) {
    case 'o': format = 0; break;
    case 'p': format = 1; break;
    case 'g': format = 2; break;
    case 'b': format = 3; break;
    default: break;
  }
  std::string_view body(reinterpret_cast<const char*>(data) + 1, size - 1);
  const ScratchDir& dir = scratch();
  dir.remove("fuzz.mtl");
  if (format == 0) {
    static constexpr std::string_view separator = "\n#mtl\n";
    if (const size_t at = body.find(separator); at != std::string_view::npos) {
      dir.write("fuzz.mtl", body.substr(at + separator.size()));
      body = body.substr(0, at + 1);
    }
  }
  const std::string path = dir.write(std::string("fuzz") + extensions[format], body);
  try {
    Scene scene;
    import_mesh_file(path, MeshImportOptions{}, scene);
  } catch (const InputError&) {
  }
  dir.remove(std::string("fuzz") + extensions[format]);
}

inline void image(const uint8_t* data, size_t size) {
  const std::string path = scratch().write("fuzz.img", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    read_image(path);
  } catch (const InputError&) {
  }
}

inline void texture(const uint8_t* data, size_t size) {
  try {
    decode_texture(std::vector<uint8_t>(data, data + size), "fuzz texture");
  } catch (const InputError&) {
  }
}

}  // namespace obscura::fuzz
