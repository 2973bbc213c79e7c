// The fuzzed entry points, one per file reader, shared by the libFuzzer harnesses (fuzz/*.cpp) and
// the regression test that replays fuzz/corpus and fuzz/regressions (tests/fuzz). Each runs one
// reader on arbitrary bytes and swallows InputError, the documented answer to bad input; any other
// exception escapes, and the harness (std::terminate) or the test reports it as a bug.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "bake/bake_checkpoint.h"
#include "core/error.h"
#include "image/image_io.h"
#include "image/texture.h"
#include "scene/mesh_import.h"
#include "render/settings.h"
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
  std::string path(const std::string& name) const { return (path_ / name).string(); }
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

// A property of a reader that fuzzing found broken: reported like a crash.
[[noreturn]] inline void property_failed(const char* what) {
  std::fprintf(stderr, "fuzz property failed: %s\n", what);
  std::abort();
}

// The first byte picks the format ('o' OBJ, 'p' PLY, 'g' glTF, 'b' GLB, 'f' FBX; any other byte
// modulo 5); the rest is the file. For OBJ, text after a line "#mtl" becomes fuzz.mtl next to it
// (seeds say "mtllib fuzz.mtl").
inline void mesh_import(const uint8_t* data, size_t size) {
  if (size == 0) return;
  static const char* const extensions[] = {".obj", ".ply", ".gltf", ".glb", ".fbx"};
  size_t format = data[0] % 5;
  switch (data[0]) {
    case 'o': format = 0; break;
    case 'p': format = 1; break;
    case 'g': format = 2; break;
    case 'b': format = 3; break;
    case 'f': format = 4; break;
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

// The settings readers (a scene's "render" and "obscurance" blocks, the sparse block, as
// scene_setup reads them): the bytes are JSON; each block is read strictly and validated, and
// whatever was read must write itself out as JSON that reads back to the same settings.
template <typename Settings>
void settings_round_trip(const nlohmann::json& block, const std::string& path) {
  Settings s;
  try {
    read_settings(block, path, "fuzz.json", s);
  } catch (const InputError&) {
    return;
  }
  try {
    validate(s);
  } catch (const InputError&) {
  }
  const nlohmann::json written = to_json(s);
  Settings again;
  try {
    read_settings(written, path, "written.json", again);
  } catch (const InputError& e) {
    property_failed(("settings written by to_json do not read back: " + std::string(e.what())).c_str());
  }
  if (to_json(again) != written) property_failed("settings read back from to_json differ");
}

inline void settings(const uint8_t* data, size_t size) {
  const nlohmann::json doc = nlohmann::json::parse(data, data + size, nullptr, false);
  if (doc.is_discarded()) return;
  const auto block = [&](const char* key) -> const nlohmann::json& {
    return doc.is_object() && doc.contains(key) ? doc[key] : doc;
  };
  settings_round_trip<RenderSettings>(block("render"), "/render");
  settings_round_trip<ObscuranceSettings>(block("obscurance"), "/obscurance");
  settings_round_trip<SparseSettings>(block("sparse"), "/sparse");
}

// The bake checkpoint reader, through save_checkpoint and load_checkpoint only (its format is the
// bake layer's business). The first byte picks the mode:
//  'r': the bytes after a 10-byte expectation (elements u8, chunk size u8, ao u8, fingerprint u8,
//       6 bytes unused) are the checkpoint file; load_checkpoint must read or refuse it.
//  otherwise: a checkpoint saved from fuzzed values (bytes 1-4: elements, chunk size, ao,
//       fingerprint; byte 5: which of those the loading bake changes, bit per field; byte 6: a
//       damage (1 flip the byte at bytes 7-8 with byte 9, 2 truncate there, 3 append byte 9);
//       then a bit per chunk that is finished, then the values). Undamaged and unchanged it must
//       load back bit for bit, leaving unfinished chunks alone; changed or damaged it must be refused.
struct CheckpointBake {
  BakeCheckpoint checkpoint;
  BakeValues values;
  CheckpointBake(size_t elements, uint32_t chunk_size, bool ao, uint8_t fingerprint) {
    // One to three named parts, as bake_fingerprint makes them; the byte picks their count and digests.
    for (int i = 0; i <= fingerprint % 3; ++i)
      checkpoint.parts.push_back({"part " + std::to_string(i), uint64_t(fingerprint) * 31 + uint64_t(i)});
    checkpoint.fingerprint = BakeFingerprint{checkpoint.parts}.digest();
    checkpoint.chunk_size = chunk_size;
    checkpoint.done.assign((elements + chunk_size - 1) / chunk_size, 0);
    values.resize(elements, ao);
  }
};

inline void fill_bytes(void* out, size_t n, const uint8_t*& data, const uint8_t* end) {
  auto* p = static_cast<uint8_t*>(out);
  for (size_t i = 0; i < n; ++i) p[i] = data < end ? *data++ : uint8_t(0x5a ^ i);
}

inline void checkpoint(const uint8_t* data, size_t size) {
  if (size < 10) return;
  const uint8_t* end = data + size;
  const ScratchDir& dir = scratch();
  const auto bake = [](const uint8_t* b) {
    return CheckpointBake(b[0] % 64, 1 + b[1] % 16, (b[2] & 1) != 0, b[3]);
  };
  if (data[0] == 'r') {
    const std::string path = dir.write("fuzz.ckpt", std::string_view(reinterpret_cast<const char*>(data) + 10, size - 10));
    CheckpointBake expected = bake(data + 1);
    try {
      load_checkpoint(path, expected.checkpoint, expected.values);
    } catch (const InputError&) {
    }
    return;
  }
  CheckpointBake saved = bake(data + 1);
  // Without elements BakeValues cannot tell an AO bake from another (both AO lists are empty).
  const uint8_t changed = data[5] & (saved.values.size() == 0 ? 11 : 15), damage = data[6] % 4;
  const size_t at = size_t(data[7]) | size_t(data[8]) << 8;
  const uint8_t byte = data[9];
  const uint8_t* rest = data + 10;
  std::vector<uint8_t> bits((saved.checkpoint.done.size() + 7) / 8);
  fill_bytes(bits.data(), bits.size(), rest, end);
  for (size_t c = 0; c < saved.checkpoint.done.size(); ++c) saved.checkpoint.done[c] = bits[c / 8] >> (c % 8) & 1;
  BakeValues& v = saved.values;
  fill_bytes(v.obscurance.data(), v.obscurance.size() * sizeof(Rgb), rest, end);
  fill_bytes(v.std_error.data(), v.std_error.size() * sizeof(Rgb), rest, end);
  fill_bytes(v.ao.data(), v.ao.size() * sizeof(float), rest, end);
  fill_bytes(v.rays.data(), v.rays.size() * sizeof(uint32_t), rest, end);
  fill_bytes(v.valid.data(), v.valid.size(), rest, end);
  const std::string path = dir.path("fuzz.ckpt");
  save_checkpoint(path, saved.checkpoint, saved.values);
  if (damage != 0) {
    std::string file;
    {
      std::ifstream in(path, std::ios::binary);
      file.assign(std::istreambuf_iterator<char>(in), {});
    }
    if (damage == 1 && !file.empty()) file[at % file.size()] = char(file[at % file.size()] ^ (byte | 1));
    if (damage == 2) file.resize(file.empty() ? 0 : at % file.size());
    if (damage == 3) file.push_back(char(byte));
    dir.write("fuzz.ckpt", file);
  }
  uint8_t expectation[4] = {data[1], data[2], data[3], data[4]};
  for (int field = 0; field < 4; ++field)
    if (changed >> field & 1) expectation[field] = uint8_t(expectation[field] + 1);
  CheckpointBake loaded = bake(expectation);
  const auto sentinel = [](BakeValues& values) {
    if (values.size() == 0) return;  // memset of a null data() is undefined even for 0 bytes
    std::memset(static_cast<void*>(values.obscurance.data()), 0xa5, values.obscurance.size() * sizeof(Rgb));
    std::memset(values.rays.data(), 0xa5, values.rays.size() * sizeof(uint32_t));
  };
  sentinel(loaded.values);
  bool refused = false;
  std::string why;
  try {
    load_checkpoint(path, loaded.checkpoint, loaded.values);
  } catch (const InputError& e) {
    refused = true;
    why = e.what();
  }
  if (changed != 0 || damage != 0) {
    if (!refused) property_failed(changed ? "a checkpoint of another bake was accepted" : "a damaged checkpoint was accepted");
    // The fingerprint is compared first: its refusal must name a part that differs.
    if ((changed & 8) && damage == 0 && why.find("part ") == std::string::npos)
      property_failed("a refused fingerprint does not name what changed");
    return;
  }
  if (refused) property_failed("a checkpoint did not load back");
  if (loaded.checkpoint.done != saved.checkpoint.done) property_failed("finished chunks differ after loading");
  BakeValues untouched;
  untouched.resize(v.size(), !v.ao.empty());
  sentinel(untouched);
  const uint32_t chunk = saved.checkpoint.chunk_size;
  for (size_t e = 0; e < v.size(); ++e) {
    const bool done = saved.checkpoint.done[e / chunk] != 0;
    const BakeValues& want = done ? v : untouched;
    const BakeValues& got = loaded.values;
    if (std::memcmp(&got.obscurance[e], &want.obscurance[e], sizeof(Rgb)) != 0 ||
        std::memcmp(&got.rays[e], &want.rays[e], sizeof(uint32_t)) != 0 ||
        (done && (std::memcmp(&got.std_error[e], &want.std_error[e], sizeof(Rgb)) != 0 ||
                  (!v.ao.empty() && std::memcmp(&got.ao[e], &want.ao[e], sizeof(float)) != 0) ||
                  got.valid[e] != want.valid[e])))
      property_failed("checkpoint values differ after loading");
  }
}

}  // namespace obscura::fuzz
