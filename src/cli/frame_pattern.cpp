#include "cli/frame_pattern.h"

#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace obscura::cli {

FramePattern::FramePattern(const std::string& pattern, const std::string& option) : pattern_(pattern) {
  const size_t name = pattern.find_last_of('/') == std::string::npos ? 0 : pattern.find_last_of('/') + 1;
  const size_t last = pattern.find_last_of('#');
  if (last == std::string::npos || last < name)
    throw InputError(pattern, option,
                     "an animation's image outputs need a frame number pattern in the file name, e.g. frames/shot_####.png "
                     "(#### becomes 0001, 0002, ...)");
  size_t first = last;
  while (first > name && pattern[first - 1] == '#') --first;
  prefix_ = pattern.substr(0, first);
  suffix_ = pattern.substr(last + 1);
  digits_ = static_cast<int>(last - first + 1);
}

std::string FramePattern::path(int frame) const {
  char number[32];
  if (frame < 0) std::snprintf(number, sizeof number, "-%0*d", digits_, -frame);
  else std::snprintf(number, sizeof number, "%0*d", digits_, frame);
  return prefix_ + number + suffix_;
}

std::string FramePattern::ffmpeg_pattern() const {
  auto escape = [](const std::string& s) {
    std::string out;
    for (char c : s) out += c == '%' ? std::string("%%") : std::string(1, c);
    return out;
  };
  return escape(prefix_) + "%0" + std::to_string(digits_) + "d" + escape(suffix_);
}

}  // namespace obscura::cli
