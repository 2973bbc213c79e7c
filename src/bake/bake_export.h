// Writing a bake's result for games and for analysis: meshes with the obscurance per vertex
// (glTF .glb COLOR_0, PLY colours), lightmaps (EXR float, PNG 8/16-bit, and inside the .glb as
// the material's occlusionTexture), and CSV rows for vertex and patch targets. Every writer goes
// through a temporary file and a rename.
#pragma once

#include <string>
#include <vector>

#include "bake/bake_elements.h"
#include "bake/baker.h"
#include "core/transform.h"
#include "image/image.h"
#include "image/image_io.h"
#include "scene/scene.h"

namespace obscura {

// One exported mesh: the scene object's triangles with per-vertex values, vertices split where
// the exported attributes differ (patches, lightmap seams).
struct BakedMesh {
  std::string name;
  uint32_t material = 0;
  std::vector<Vec3> positions, normals;
  std::vector<Rgb> obscurance;      // vertex and patch targets
  std::vector<float> ao;            // vertex and patch targets with AO
  std::vector<Rgb> ambient;         // vertex and patch targets with --ambient local: the local IA
  std::vector<Vec2> uvs;            // the object's texture coordinates, when it has them
  std::vector<Vec2> lightmap_uvs;   // atlas target
  std::vector<uint32_t> indices;
};

std::vector<BakedMesh> baked_meshes(const Scene& scene, const BakeElements& elements, const BakeValues& values);

// The lightmap of an atlas bake: layers "obscurance", "ao" (when baked) and "valid" (1 where a
// texel was baked and valid, 0.5 where it was filled from neighbours or padded, 0 empty). Invalid
// texels are filled and charts dilated by `padding` texels.
Image lightmap_image(const BakeElements& elements, const BakeValues& values, int padding);

// What W means, for the exports that follow glTF's "1 = unoccluded" (COLOR_0, occlusionTexture):
// an open point's W is Rave with colour bleeding and 1 without, so they divide by it.
struct BakeNormalisation {
  bool color_bleeding = true;
  Rgb average_reflectivity{1.0f};  // Rave, as the bake used it
  Rgb ambient_intensity{0.0f};     // IA, recorded beside: a shader's indirect light is R IA W
  Rgb open_value() const { return color_bleeding ? average_reflectivity : Rgb(1.0f); }
  // W / open_value() per channel, clamped to [0, 1] (near surfaces brighter than Rave it would exceed 1).
  Rgb normalised(Rgb w) const;
};

// The grey value for occlusion maps: the AO when baked, W without colour bleeding, or W's
// luminance over Rave's (W with colour bleeding tends to Rave in the open), clamped to [0, 1].
float occlusion_value(Rgb w, const float* ao, bool color_bleeding, Rgb average_reflectivity);

// x,y,z,nx,ny,nz,r,g,b[,ao] per element (the ao column when it was baked), full float precision.
void write_bake_csv(const std::string& path, const BakeElements& elements, const BakeValues& values);
// Binary little-endian PLY: float x y z nx ny nz, uchar red green blue (sRGB of W), float
// obscurance_r/g/b (linear W) and, when AO was baked, ao.
void write_bake_ply(const std::string& path, const std::vector<BakedMesh>& meshes);

struct GlbLightmap {
  std::vector<uint8_t> obscurance_png;  // RGB lightmap, normalised W (sRGB 8-bit)
  std::vector<uint8_t> occlusion_png;   // grey occlusion (linear 8-bit)
};
// The PNGs a .glb embeds for an atlas bake: the lightmap's W normalised (BakeNormalisation) and
// its occlusion_value() map. `what` names the output in error messages.
GlbLightmap glb_lightmap(const Image& lightmap, const BakeNormalisation& normalisation, const std::string& what);

// An animation for write_bake_glb: the meshes are given at the first frame; per later frame, how
// each mesh moved from there (rigid motion and scale: glTF animates translation, rotation and
// scale) and the raw W of the vertices whose W differs from the first frame's.
struct GlbMeshFrame {
  Transform motion;                // first frame's place -> this frame's
  std::vector<uint32_t> vertices;  // ascending
  std::vector<Rgb> obscurance;     // raw W of those vertices at this frame
};
struct GlbAnimation {
  double fps = 24;
  // frames[k][m]: mesh m (of the non-empty meshes, in order) at frame first + k + 1.
  std::vector<std::vector<GlbMeshFrame>> frames;
};

// glTF 2.0 binary: one mesh per object with the scene's materials (base colour factor and
// texture, alpha mode and cutoff, double-sidedness, emission), COLOR_0 = normalised W (vertex
// and patch targets) or TEXCOORD_1 + the lightmap as the material's occlusionTexture (R channel)
// with the normalised RGB lightmap beside it (extras.obscura_lightmap). The root's
// extras.obscura says how W was normalised, with Rave and IA.
//
// With `animation`, the file also plays the bake's frames: each mesh with colour changes has one
// morph target per later frame whose COLOR_0 holds the change of the normalised W (a sparse
// accessor: only the vertices that changed), and one animation drives the targets' weights
// (STEP: frame k shows target k alone) and the moving meshes' nodes (LINEAR translation,
// rotation, scale sampled at every frame). Throws InputError when a motion has shear, which glTF
// cannot animate.
void write_bake_glb(const std::string& path, const Scene& scene, const std::vector<BakedMesh>& meshes,
                    const GlbLightmap* lightmap, const BakeNormalisation& normalisation,
                    const GlbAnimation* animation = nullptr);

}  // namespace obscura
