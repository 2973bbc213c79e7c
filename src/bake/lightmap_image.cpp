// An atlas bake's texels as a lightmap image, with invalid texels filled and charts dilated.
#include <algorithm>

#include "bake/bake_export.h"
#include "core/error.h"

namespace obscura {

float occlusion_value(Rgb w, const float* ao, bool color_bleeding, Rgb average_reflectivity) {
  float v = 0;
  if (ao) v = *ao;
  else if (!color_bleeding) v = w.luminance();
  else {
    const float rave = average_reflectivity.luminance();
    v = rave > 0 ? w.luminance() / rave : 0.0f;
  }
  return v > 0 ? std::min(v, 1.0f) : 0.0f;  // NaN -> 0
}

Rgb BakeNormalisation::normalised(Rgb w) const {
  const Rgb open = open_value();
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    const float v = open[c] > 0 ? w[c] / open[c] : 0.0f;
    out[c] = v > 0 ? std::min(v, 1.0f) : 0.0f;  // NaN -> 0
  }
  return out;
}

GlbLightmap glb_lightmap(const Image& lightmap, const BakeNormalisation& normalisation, const std::string& what) {
  Image maps(lightmap.width, lightmap.height);
  maps.add_layer("occlusion");
  maps.add_layer("obscurance");
  // Taken after both add_layer calls: each may move the layers.
  ImageLayer& grey = *maps.find("occlusion");
  ImageLayer& colour = *maps.find("obscurance");
  const ImageLayer* w = lightmap.find("obscurance");
  const ImageLayer* ao = lightmap.find("ao");
  if (!w) throw InputError(what, "", "the lightmap has no obscurance layer");
  for (size_t k = 0; k < grey.pixels.size(); ++k) {
    grey.pixels[k] = Rgb(occlusion_value(w->pixels[k], ao ? &ao->pixels[k].r : nullptr, normalisation.color_bleeding,
                                         normalisation.average_reflectivity));
    colour.pixels[k] = normalisation.normalised(w->pixels[k]);
  }
  return {encode_png(maps, "obscurance", PngEncoding::Srgb8, what),
          encode_png(maps, "occlusion", PngEncoding::Linear8, what)};
}

Image lightmap_image(const BakeElements& elements, const BakeValues& values, int padding) {
  const int width = elements.atlas.width, height = elements.atlas.height;
  const size_t n = size_t(width) * size_t(height);
  std::vector<float> r(n, 0), g(n, 0), b(n, 0), a(n, 0), ir(n, 0), ig(n, 0), ib(n, 0);
  const bool ambient = !values.ambient.empty();
  std::vector<TexelState> state(n, TexelState::Empty);
  std::vector<uint8_t> baked(n, 0);
  for (size_t i = 0; i < elements.texels.size(); ++i) {
    const LightmapTexel& t = elements.texels[i];
    const size_t k = size_t(t.y) * size_t(width) + t.x;
    r[k] = values.obscurance[i].r, g[k] = values.obscurance[i].g, b[k] = values.obscurance[i].b;
    if (!values.ao.empty()) a[k] = values.ao[i];
    if (ambient) ir[k] = values.ambient[i].r, ig[k] = values.ambient[i].g, ib[k] = values.ambient[i].b;
    state[k] = values.valid[i] ? TexelState::Valid : TexelState::Invalid;
    baked[k] = values.valid[i];
  }
  std::vector<std::vector<float>*> channels = {&r, &g, &b};
  if (!values.ao.empty()) channels.push_back(&a);
  if (ambient) channels.insert(channels.end(), {&ir, &ig, &ib});
  fill_and_dilate(channels, state, width, height, padding);

  Image image(width, height);
  image.add_layer("obscurance");
  if (!values.ao.empty()) image.add_layer("ao");
  if (ambient) image.add_layer("ambient");  // --ambient local: the local IA per texel
  image.add_layer("valid");
  ImageLayer& obscurance = *image.find("obscurance");
  ImageLayer* ao = image.find("ao");
  for (size_t k = 0; k < n; ++k) {
    obscurance.pixels[k] = {r[k], g[k], b[k]};
    if (ao) ao->pixels[k] = Rgb(a[k]);
  }
  if (ImageLayer* ia = image.find("ambient"))
    for (size_t k = 0; k < n; ++k) ia->pixels[k] = {ir[k], ig[k], ib[k]};
  ImageLayer& valid = *image.find("valid");
  for (size_t k = 0; k < n; ++k)
    valid.pixels[k] = Rgb(baked[k] ? 1.0f : state[k] == TexelState::Valid ? 0.5f : 0.0f);
  return image;
}

}  // namespace obscura
