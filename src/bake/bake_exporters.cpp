#include "bake/bake_exporters.h"

#include <cctype>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_extension.h"
#include "image/image_io.h"

namespace obscura {

const std::vector<BakedMesh>& BakeOutput::meshes() const {
  if (!mesh_cache) mesh_cache = baked_meshes(scene, elements, values);
  return *mesh_cache;
}

namespace {

void write_glb(const std::string& path, const BakeOutput& b) {
  std::optional<GlbLightmap> maps;
  if (b.lightmap) maps = glb_lightmap(*b.lightmap, b.obscurance.color_bleeding, b.ambient.average_reflectivity, path);
  write_bake_glb(path, b.scene, b.meshes(), maps ? &*maps : nullptr);
}

void write_ply(const std::string& path, const BakeOutput& b) { write_bake_ply(path, b.meshes()); }

void write_csv(const std::string& path, const BakeOutput& b) { write_bake_csv(path, b.elements, b.values); }

void write_lightmap_exr(const std::string& path, const BakeOutput& b) { write_exr(path, *b.lightmap); }

void write_lightmap_png(const std::string& path, const BakeOutput& b) {
  write_png(path, *b.lightmap, "obscurance", b.png_depth == 16 ? PngEncoding::Linear16 : PngEncoding::Srgb8);
}

void write_summary(const std::string& path, const BakeOutput& b) { write_file_atomically(path, b.summary.dump(2) + "\n"); }

// The one table of bake outputs.
constexpr BakeExporter kExporters[] = {
    {".glb", true, true, &write_glb},
    {".ply", true, false, &write_ply},
    {".csv", true, false, &write_csv},
    {".exr", false, true, &write_lightmap_exr},
    {".png", false, true, &write_lightmap_png},
    {".json", true, true, &write_summary},
};

// ".glb, .ply or .csv" of the exporters `keep` selects.
template <class Keep>
std::string extension_list(Keep keep) {
  std::vector<std::string> names;
  for (const BakeExporter& e : kExporters)
    if (keep(e)) names.emplace_back(e.extension);
  std::string out;
  for (size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

}  // namespace

std::span<const BakeExporter> bake_exporters() { return kExporters; }

const BakeExporter& bake_exporter_for(const std::string& path, BakeTarget target) {
  const std::string ext = lower_extension(path);
  const bool atlas = target == BakeTarget::Atlas;
  for (const BakeExporter& e : kExporters) {
    if (ext != e.extension) continue;
    if (atlas && !e.atlas)
      throw InputError(path, "", ext + " holds per-vertex or per-patch values; an atlas goes to " +
                                     extension_list([](const BakeExporter& x) { return x.atlas; }));
    if (!atlas && !e.per_element)
      throw InputError(path, "", std::string("lightmap images need --target atlas (a ") + bake_target_name(target) +
                                     " bake goes to " +
                                     extension_list([](const BakeExporter& x) { return x.per_element; }) + ")");
    return e;
  }
  throw InputError(path, "", "unknown output format (use " + extension_list([](const BakeExporter&) { return true; }) +
                                 ")");
}

}  // namespace obscura
