#include "cli/ffmpeg_video.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"

extern char** environ;

namespace obscura::cli {

std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) return candidate;
  }
  return "";
}

void check_ffmpeg(const std::string& video) {
  if (find_ffmpeg().empty())
    throw SystemError(video + ": cannot write a video: ffmpeg is not on PATH (install Debian's ffmpeg: "
                              "scripts/setup does), or write numbered .png/.exr frames only");
}

void encode_video(const std::string& frames, int first, int count, double fps, const std::string& video) {
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) check_ffmpeg(video);
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  write_atomically(video, [&](const std::string& temp) {
    // yuv420p needs even sizes: pad an odd width or height by one black line.
    std::vector<std::string> args = {ffmpeg,           "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                                     "-framerate",     rate,       "-start_number", std::to_string(first),
                                     "-i",             frames,     "-frames:v",     std::to_string(count),
                                     "-vf",            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                     "-c:v",           "libx264",  "-preset",       "medium", "-crf", "18",
                                     "-pix_fmt",       "yuv420p",  "-movflags",     "+faststart",
                                     "-f",             "mp4",      temp};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int spawned = ::posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ);
    if (spawned != 0) throw SystemError(video + ": cannot run " + ffmpeg + ": " + std::strerror(spawned));
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
      if (errno != EINTR) throw SystemError(video + ": waiting for ffmpeg: " + std::strerror(errno));
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw SystemError(video + ": ffmpeg failed (" +
                        (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                           : "killed by signal " + std::to_string(WTERMSIG(status))) +
                        ")");
  });
}

}  // namespace obscura::cli
