// `--frames A:B` for the commands that run over an animation (animate, bake --animate).
#pragma once

#include <string>

#include "scene/animation.h"

namespace obscura::cli {

struct FrameRange {
  int first = 0, last = 0;  // inclusive
  int count() const { return last - first + 1; }
};

// "A:B" (inclusive), "A:", ":B", "N", or empty for the whole animation. Throws InputError naming
// --frames for text that is not a range, an empty range, or frames outside the animation.
FrameRange parse_frame_range(const std::string& text, const Animation& animation);

}  // namespace obscura::cli
