// fill_and_dilate: filling texels the bake could not use, and padding charts for bilinear lookups.
#include <cstdint>
#include <vector>

#include "bake/lightmap_atlas.h"

namespace obscura {

void fill_and_dilate(std::vector<std::vector<float>*> channels, std::vector<TexelState>& state, int width, int height,
                     int padding) {
  if (width <= 0 || height <= 0) return;
  const size_t n = static_cast<size_t>(width) * height;
  const auto for_neighbours = [&](size_t i, auto&& f) {
    const int x = static_cast<int>(i % width), y = static_cast<int>(i / width);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || x + dx < 0 || x + dx >= width || y + dy < 0 || y + dy >= height) continue;
        f(static_cast<size_t>(y + dy) * width + (x + dx));
      }
  };
  // Rings of `target` texels next to valid ones take the mean of their valid neighbours (as they
  // were before the ring), until none is left or `rounds` rings are done (negative: no limit).
  const auto grow = [&](TexelState target, int rounds) {
    std::vector<uint8_t> queued(n, 0);
    std::vector<size_t> ring, next;
    for (size_t i = 0; i < n; ++i) {
      if (state[i] != target) continue;
      bool near_valid = false;
      for_neighbours(i, [&](size_t j) { near_valid = near_valid || state[j] == TexelState::Valid; });
      if (near_valid) ring.push_back(i), queued[i] = 1;
    }
    std::vector<float> values;
    for (int round = 0; !ring.empty() && (rounds < 0 || round < rounds); ++round) {
      values.assign(ring.size() * channels.size(), 0);
      for (size_t r = 0; r < ring.size(); ++r) {
        int count = 0;
        for_neighbours(ring[r], [&](size_t j) {
          if (state[j] != TexelState::Valid) return;
          ++count;
          for (size_t c = 0; c < channels.size(); ++c) values[r * channels.size() + c] += (*channels[c])[j];
        });
        for (size_t c = 0; c < channels.size(); ++c) values[r * channels.size() + c] /= static_cast<float>(count);
      }
      for (size_t r = 0; r < ring.size(); ++r) {
        for (size_t c = 0; c < channels.size(); ++c) (*channels[c])[ring[r]] = values[r * channels.size() + c];
        state[ring[r]] = TexelState::Valid;
      }
      next.clear();
      for (size_t i : ring)
        for_neighbours(i, [&](size_t j) {
          if (state[j] == target && !queued[j]) queued[j] = 1, next.push_back(j);
        });
      ring.swap(next);
    }
  };
  grow(TexelState::Invalid, -1);
  grow(TexelState::Empty, padding);
}

}  // namespace obscura
