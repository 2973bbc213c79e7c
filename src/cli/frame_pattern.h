// Numbered outputs of an animation: "frames/ball_####.png" names frame 7 "frames/ball_0007.png"
// (the last run of '#' in the file name, Blender's convention; the number is zero-padded to the
// run's length and grows past it; negative frames get a '-').
#pragma once

#include <string>

namespace obscura::cli {

class FramePattern {
 public:
  // Throws InputError naming `option` when the file name has no '#'.
  FramePattern(const std::string& pattern, const std::string& option);
  std::string path(int frame) const;
  // The same file names in ffmpeg's image-sequence syntax ("frames/ball_%04d.png"), '%' escaped.
  std::string ffmpeg_pattern() const;
  const std::string& pattern() const { return pattern_; }
  // The text before the '#' run ("frames/shot_").
  const std::string& prefix() const { return prefix_; }

 private:
  std::string pattern_, prefix_, suffix_;
  int digits_ = 0;
};

}  // namespace obscura::cli
