// Figures of the sampler study: false-colour maps (fig. 4.6, 4.8) drawn with the image layer, and
// the MSE-against-time chart (fig. 4.5) drawn by gnuplot (Debian's gnuplot-nox, pngcairo).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "study/sampler_study.h"

namespace obscura {

// The viridis-like colour of t in [0,1] (clamped), as linear RGB: dark blue-violet through green
// to yellow, monotonic in lightness so it prints in grey too.
Rgb false_colour(float t);

// A width x height PNG of `values` mapped linearly from [0, vmax] through false_colour; pixels
// where `mask` is false are white. Throws like write_png.
void write_false_colour_png(const std::filesystem::path& path, const std::vector<float>& values,
                            const std::vector<bool>& mask, uint32_t width, uint32_t height, float vmax);

// Writes `stem`.dat (one block per sampler: seconds, mse, mse_stderr, samples) and `stem`.gp, and
// runs gnuplot on it to draw `stem`.png: MSE against time per image on log-log axes, one line per
// sampler with error bars. Returns false (the data and script are still written) when gnuplot
// cannot be started; throws SystemError when it runs and fails.
bool write_mse_chart(const std::filesystem::path& stem, const SamplerStudyResult& result, const std::string& title);

// One labelled map of a panel figure.
struct MapPanel {
  std::string label;
  const std::vector<float>* values;
};

// A paper figure of maps side by side (`columns` per row) on one false-colour scale [0, vmax]
// with a labelled colour bar, drawn by gnuplot into `stem`.png from `stem`.gp and one matrix file
// per map (`stem`_K.dat). Pixels where `mask` is false are left white. Returns false when gnuplot
// cannot be started, like write_mse_chart.
bool write_map_figure(const std::filesystem::path& stem, const std::vector<MapPanel>& panels,
                      const std::vector<bool>& mask, uint32_t width, uint32_t height, float vmax,
                      const std::string& title, const std::string& scale_label, int columns);

}  // namespace obscura
