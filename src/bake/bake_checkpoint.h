// Checkpoints of a bake: which chunks of elements are finished and their values, so an
// interrupted bake resumes where it stopped. Values depend only on the element index, so a
// resumed bake is bit-identical to an uninterrupted one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bake/bake_elements.h"
#include "bake/baker.h"
#include "scene/scene.h"

namespace obscura {

// One thing a bake's values depend on, named as a user would name what they edited
// ("material 'glass' field 'ior'", "setting 'bake.rays'", "object 'floor' geometry"), and a
// digest of its content.
struct FingerprintPart {
  std::string name;
  uint64_t digest = 0;
};

struct BakeFingerprint {
  std::vector<FingerprintPart> parts;
  uint64_t digest() const;  // of every part, names included
};

// Everything the values of a bake depend on: every material field (the scene reader's own field
// table, textures by their texels), every object's name, material, geometry (world space, so
// transforms count), normals and both uv sets, the point and directional lights when they set
// Rave (`--ambient lightshot`; otherwise they change only IA, which is not baked), every leaf of
// `settings` (named by its path, "bake.rays") and the bake elements themselves (points, normals,
// texels). The camera changes no value and is left out.
BakeFingerprint bake_fingerprint(const Scene& scene, const nlohmann::json& settings, const BakeElements& elements);

// "material 'glass' field 'ior' differs; setting 'bake.rays' differs": the parts of `current`
// that `saved` lacks or holds with another digest, and those only `saved` has (at most four, then
// a count of the rest). Empty when they agree part for part.
std::string fingerprint_differences(const std::vector<FingerprintPart>& saved,
                                    const std::vector<FingerprintPart>& current);

struct BakeCheckpoint {
  uint64_t fingerprint = 0;            // BakeFingerprint::digest() of the bake
  std::vector<FingerprintPart> parts;  // its parts: saved, so that a refusal can name what changed
  uint32_t chunk_size = 0;
  std::vector<uint8_t> done;  // per chunk
};

// Written through a temporary file and a rename, so a crash while saving keeps the previous one.
// Reads only the finished chunks' values, so it may run while other chunks are being baked.
void save_checkpoint(const std::string& path, const BakeCheckpoint& checkpoint, const BakeValues& values);

// Reads `path` into `checkpoint` and the finished chunks' values into `values` (already resized).
// Throws InputError naming the file when it is missing, damaged, of another format version, or
// from another scene or other settings (fingerprint, chunk size or element count differ; the
// message names the parts that changed when both sides have them).
void load_checkpoint(const std::string& path, BakeCheckpoint& checkpoint, BakeValues& values);

}  // namespace obscura
