#include "cli/frame_range.h"

#include "core/error.h"

namespace obscura::cli {

namespace {

int parse_frame(const std::string& text, const std::string& whole) {
  size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw InputError("", "--frames", "'" + whole + "' is not a frame range (use A:B, A:, :B or N)");
  return value;
}

}  // namespace

FrameRange parse_frame_range(const std::string& text, const Animation& animation) {
  FrameRange range{animation.first_frame, animation.last_frame};
  if (!text.empty()) {
    const size_t colon = text.find(':');
    if (colon == std::string::npos) {
      range.first = range.last = parse_frame(text, text);
    } else {
      if (colon > 0) range.first = parse_frame(text.substr(0, colon), text);
      if (colon + 1 < text.size()) range.last = parse_frame(text.substr(colon + 1), text);
    }
  }
  const std::string animation_range =
      "the animation's frames are " + std::to_string(animation.first_frame) + ".." + std::to_string(animation.last_frame);
  if (range.first > range.last)
    throw InputError("", "--frames", "'" + text + "' is empty: its first frame is after its last");
  if (!animation.contains(range.first) || !animation.contains(range.last))
    throw InputError("", "--frames", "'" + text + "' is outside the animation: " + animation_range);
  return range;
}

}  // namespace obscura::cli
