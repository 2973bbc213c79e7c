// Videos through Debian's ffmpeg, run as a separate program (no shell: file names pass through
// untouched): H.264 in MP4, yuv420p so every player reads it.
#pragma once

#include <string>

namespace obscura::cli {

// The ffmpeg program on PATH, or "" when there is none.
std::string find_ffmpeg();

// Throws SystemError naming `video` and what to do when ffmpeg is missing; commands call it
// before any frame is rendered.
void check_ffmpeg(const std::string& video);

// Encodes frames first .. first + count - 1 of `frames` (ffmpeg's %0Nd image-sequence syntax) at
// `fps` into `video`, through a temporary file and a rename. Throws SystemError with ffmpeg's
// exit status when it fails (its own messages went to stderr).
void encode_video(const std::string& frames, int first, int count, double fps, const std::string& video);

}  // namespace obscura::cli
