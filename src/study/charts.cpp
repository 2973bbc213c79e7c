#include "study/charts.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "image/image_io.h"
#include "image/tone_map.h"

extern char** environ;

namespace obscura {

namespace {

// Control points of a viridis-like ramp in display (sRGB) values, evenly spaced in t.
constexpr float kRamp[][3] = {{0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
                              {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
                              {0.135f, 0.659f, 0.518f}, {0.267f, 0.749f, 0.441f}, {0.478f, 0.821f, 0.318f},
                              {0.741f, 0.873f, 0.150f}, {0.993f, 0.906f, 0.144f}};
constexpr int kRampSize = sizeof(kRamp) / sizeof(kRamp[0]);

// A string gnuplot reads back verbatim: single quotes, with ' written twice.
std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw SystemError(path.string() + ": cannot write");
}

}  // namespace

Rgb false_colour(float t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * (kRampSize - 1);
  const int i = std::min(static_cast<int>(t), kRampSize - 2);
  const float f = t - i;
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = srgb_to_linear(kRamp[i][k] * (1 - f) + kRamp[i + 1][k] * f);
  return c;
}

void write_false_colour_png(const std::filesystem::path& path, const std::vector<float>& values,
                            const std::vector<bool>& mask, uint32_t width, uint32_t height, float vmax) {
  Image img(static_cast<int>(width), static_cast<int>(height));
  ImageLayer& layer = img.add_layer("map");
  const float inv = vmax > 0 ? 1.0f / vmax : 0.0f;
  for (size_t i = 0; i < layer.pixels.size(); ++i) layer.pixels[i] = mask[i] ? false_colour(values[i] * inv) : Rgb(1.0f);
  write_png(path.string(), img, "map");
}

bool write_mse_chart(const std::filesystem::path& stem, const SamplerStudyResult& result, const std::string& title) {
  std::filesystem::path dat = stem, gp = stem, png = stem;
  dat += ".dat";
  gp += ".gp";
  png += ".png";
  std::vector<std::string> samplers;
  for (const SamplerStudyCell& c : result.cells)
    if (std::find(samplers.begin(), samplers.end(), c.sampler) == samplers.end()) samplers.push_back(c.sampler);
  std::string data = "# seconds_per_image mse mse_stderr samples; one block per sampler\n";
  for (const std::string& s : samplers) {
    data += "# " + s + "\n";
    for (const SamplerStudyCell& c : result.cells) {
      if (c.sampler != s) continue;
      char line[160];
      std::snprintf(line, sizeof line, "%.6g %.6g %.6g %u\n", c.seconds, c.mse, c.mse_stderr, c.samples);
      data += line;
    }
    data += "\n\n";
  }
  write_text(dat, data);

  // Colour-blind-safe palette (Okabe and Ito) and one point shape per sampler.
  const char* colours[] = {"#000000", "#E69F00", "#56B4E9", "#009E73", "#D55E00", "#0072B2", "#CC79A7", "#F0E442"};
  std::string script =
      "set terminal pngcairo size 1000,720 enhanced font 'DejaVu Sans,14' linewidth 1.6\n"
      "set output " + gnuplot_quote(png.string()) + "\n"
      "set title " + gnuplot_quote(title) + "\n"
      "set logscale xy\n"
      "set format y '10^{%L}'\n"
      "set xlabel 'CPU time per image (s)'\n"
      "set ylabel 'MSE of W (mean over pixels)'\n"
      "set key top right box opaque samplen 2\n"
      "set grid xtics ytics mxtics mytics lc rgb '#e0e0e0' lw 0.8\n"
      "set border lw 1.2\n"
      "plot \\\n";
  for (size_t i = 0; i < samplers.size(); ++i) {
    char entry[400];
    std::snprintf(entry, sizeof entry,
                  "  %s index %zu using 1:2:3 with yerrorlines lc rgb '%s' pt %zu ps 1.4 lw 2 title %s%s\n",
                  gnuplot_quote(dat.string()).c_str(), i, colours[i % 8], i % 2 ? (i + 3) : (i + 5),
                  gnuplot_quote(samplers[i]).c_str(), i + 1 < samplers.size() ? ", \\" : "");
    script += entry;
  }
  write_text(gp, script);

  std::string gp_path = gp.string();
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, gp_path.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv, environ) != 0) return false;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw SystemError(std::string("gnuplot: ") + std::strerror(errno));
  // posix_spawnp may report a missing program only through the child's exit code 127.
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return false;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw SystemError("gnuplot failed on " + gp.string() + " (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
  return true;
}

}  // namespace obscura
