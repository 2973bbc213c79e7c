// The output formats of a bake, one table: the extension, the targets it holds, and its writer.
// The command checks every output against the table before the bake starts, and writes through
// it afterwards, so a format is one writer plus one line here.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bake/bake_export.h"
#include "bake/bake_settings.h"
#include "bake/baker.h"
#include "obscurance/ambient.h"
#include "scene/scene.h"

namespace obscura {

// Everything a writer may use, built once per bake however many files are written.
struct BakeOutput {
  const Scene& scene;
  const BakeElements& elements;
  const BakeValues& values;
  const BakeSettings& bake;
  const ObscuranceSettings& obscurance;
  const AmbientTerm& ambient;       // Rave and IA the values were baked with
  const Image* lightmap;            // atlas bakes: lightmap_image(), else null
  const nlohmann::json& summary;    // bake_summary()
  int png_depth = 8;                // PNG lightmaps: 8 (sRGB) or 16 (linear)

  // The exported meshes (vertices split where values differ), built on first use into `mesh_cache`.
  const std::vector<BakedMesh>& meshes() const;
  mutable std::optional<std::vector<BakedMesh>> mesh_cache = {};
};

struct BakeExporter {
  const char* extension;  // lower case, with the dot: ".glb"
  bool per_element;       // holds vertex and patch bakes
  bool atlas;             // holds atlas (lightmap) bakes
  void (*write)(const std::string& path, const BakeOutput& bake);
};

// Registry order: .glb, .ply, .csv, .exr, .png, .json.
std::span<const BakeExporter> bake_exporters();

// The exporter for `path`'s extension, compared case-insensitively. Throws InputError naming the
// path and listing the formats when none matches or when it does not hold `target` bakes.
const BakeExporter& bake_exporter_for(const std::string& path, BakeTarget target);

}  // namespace obscura
