// Checkpoints of a bake: which chunks of elements are finished and their values, so an
// interrupted bake resumes where it stopped. Values depend only on the element index, so a
// resumed bake is bit-identical to an uninterrupted one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bake/baker.h"
#include "scene/scene.h"

namespace obscura {

// Identifies what was baked: the scene's geometry and materials and every setting that changes a
// value. A checkpoint is only resumed with the same fingerprint.
uint64_t bake_fingerprint(const Scene& scene, const nlohmann::json& settings, size_t element_count);

struct BakeCheckpoint {
  uint64_t fingerprint = 0;
  uint32_t chunk_size = 0;
  std::vector<uint8_t> done;  // per chunk
};

// Written through a temporary file and a rename, so a crash while saving keeps the previous one.
void save_checkpoint(const std::string& path, const BakeCheckpoint& checkpoint, const BakeValues& values);

// Reads `path` into `checkpoint` and the finished chunks' values into `values` (already resized).
// Throws InputError naming the file when it is missing, damaged, or from another scene or
// other settings (fingerprint, chunk size or element count differ).
void load_checkpoint(const std::string& path, BakeCheckpoint& checkpoint, BakeValues& values);

}  // namespace obscura
