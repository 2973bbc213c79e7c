#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.h"

namespace obscura {

namespace {

std::atomic<unsigned> counter{0};

// A hidden sibling of `path`, unique to this process and call. It keeps the extension: some
// writers choose the format from it.
std::filesystem::path temporary_beside(const std::filesystem::path& path, const char* tag) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  return dir / ("." + path.stem().string() + "." + tag + std::to_string(::getpid()) + "_" +
                std::to_string(counter++) + path.extension().string());
}

[[noreturn]] void cannot_write(const std::filesystem::path& path, int error) {
  throw SystemError(path.string() + ": cannot write: " + std::strerror(error));
}

}  // namespace

void check_writable(const std::filesystem::path& path) {
  if (path.empty()) throw SystemError("cannot write: the output path is empty");
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status)) cannot_write(path, EISDIR);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw SystemError(path.string() + ": cannot write: it exists and is not a regular file");
  const std::filesystem::path probe = temporary_beside(path, "check");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) cannot_write(path, errno);
  ::close(fd);
  ::unlink(probe.c_str());
}

void write_atomically(const std::filesystem::path& path, const std::function<void(const std::string&)>& write) {
  check_writable(path);
  const std::filesystem::path temp = temporary_beside(path, "tmp");
  std::error_code ec;
  try {
    write(temp.string());
  } catch (...) {
    std::filesystem::remove(temp, ec);
    throw;
  }
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    cannot_write(path, ec.value());
  }
}

void write_file_atomically(const std::filesystem::path& path, const std::string& contents) {
  write_atomically(path, [&](const std::string& temp) {
    // stdio rather than a stream: its errors keep errno (ENOSPC, EIO) for the message.
    FILE* f = std::fopen(temp.c_str(), "wb");
    if (!f) cannot_write(path, errno);
    const bool written = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size();
    int error = written ? 0 : errno;
    if (std::fclose(f) != 0 && error == 0) error = errno;
    if (!written && error == 0) error = EIO;
    if (error) cannot_write(path, error);
  });
}

}  // namespace obscura
