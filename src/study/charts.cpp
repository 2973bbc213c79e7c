#include "study/charts.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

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
  for (char c : s) {
    out.push_back(c);
    if (c == '\'') out.push_back(c);
  }
  out.push_back('\'');
  return out;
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

namespace {

// Runs gnuplot on `script` with its messages in `script`.log (it warns about every masked pixel,
// which is not news); false when it cannot be started, SystemError (with the log) when it fails.
bool run_gnuplot(const std::filesystem::path& script) {
  std::string gp_path = script.string(), log_path = gp_path + ".log";
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, gp_path.data(), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return false;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw SystemError(std::string("gnuplot: ") + std::strerror(errno));
  // posix_spawnp may report a missing program only through the child's exit code 127.
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return false;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream log(log_path);
    std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    if (text.size() > 2000) text.erase(0, text.size() - 2000).insert(0, "...");
    throw SystemError("gnuplot failed on " + gp_path + ": " + text);
  }
  return true;
}

}  // namespace

bool write_map_figure(const std::filesystem::path& stem, const std::vector<MapPanel>& panels,
                      const std::vector<bool>& mask, uint32_t width, uint32_t height, float vmax,
                      const std::string& title, const std::string& scale_label, int columns) {
  std::filesystem::path gp = stem, png = stem;
  gp += ".gp";
  png += ".png";
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  const int panel_w = 330, panel_h = static_cast<int>(panel_w * double(height) / width), bar = 150, head = 40;
  std::string script;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "set terminal pngcairo size %d,%d enhanced font 'DejaVu Sans,12'\n"
                "set output %s\nset multiplot title %s\n",
                columns * panel_w + bar, rows * (panel_h + 30) + head, gnuplot_quote(png.string()).c_str(),
                gnuplot_quote(title).c_str());
  script += buf;
  script +=
      "set palette defined (0 '#440154', 0.1 '#482475', 0.2 '#414487', 0.3 '#355f8d', 0.4 '#2a788e', "
      "0.5 '#21918c', 0.6 '#22a884', 0.7 '#44bf70', 0.8 '#7ad151', 0.9 '#bddf26', 1 '#fde725')\n"
      "unset xtics\nunset ytics\nunset border\nunset key\nset size ratio -1\nset datafile missing '-'\n";
  std::snprintf(buf, sizeof buf, "set cbrange [0:%g]\nset xrange [-0.5:%g]\nset yrange [%g:-0.5]\n", vmax,
                width - 0.5, height - 0.5);
  script += buf;
  for (size_t k = 0; k < panels.size(); ++k) {
    std::filesystem::path dat = stem;
    dat += "_";
    dat += std::to_string(k);
    dat += ".dat";
    std::string text;
    text.reserve(size_t{width} * height * 10);
    for (uint32_t y = 0; y < height; ++y) {
      for (uint32_t x = 0; x < width; ++x) {
        const size_t i = size_t{y} * width + x;
        char v[32];
        if (mask[i]) std::snprintf(v, sizeof v, "%s%.4g", x ? " " : "", (*panels[k].values)[i]);
        else std::snprintf(v, sizeof v, "%s-", x ? " " : "");
        text += v;
      }
      text += "\n";
    }
    write_text(dat, text);
    const int col = static_cast<int>(k) % columns, row = static_cast<int>(k) / columns;
    const double fw = 1.0 / (columns * panel_w + bar), fh = 1.0 / (rows * (panel_h + 30) + head);
    // The last map carries the colour bar, placed in screen coordinates right of the grid.
    std::string colorbox = "unset colorbox";
    if (k + 1 == panels.size()) {
      char cb[256];
      std::snprintf(cb, sizeof cb, "set colorbox user origin %g,0.12 size 0.022,0.7\nset cblabel %s",
                    columns * panel_w * fw + 0.015, gnuplot_quote(scale_label).c_str());
      colorbox = cb;
    }
    std::snprintf(buf, sizeof buf,
                  "set origin %g,%g\nset size %g,%g\nset title %s offset 0,-0.5\n%s\n"
                  "plot %s matrix with image\n",
                  col * panel_w * fw, 1 - head * fh - (row + 1) * (panel_h + 30) * fh, panel_w * fw,
                  (panel_h + 30) * fh, gnuplot_quote(panels[k].label).c_str(), colorbox.c_str(),
                  gnuplot_quote(dat.string()).c_str());
    script += buf;
  }
  script += "unset multiplot\n";
  write_text(gp, script);
  return run_gnuplot(gp);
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
  return run_gnuplot(gp);
}

}  // namespace obscura
