#include "core/atomic_file.h"

#include <atomic>
#include <fstream>
#include <unistd.h>

#include "core/error.h"

namespace obscura {

void write_atomically(const std::filesystem::path& path, const std::function<void(const std::string&)>& write) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(path.string(), "", "output directory does not exist");
  if (::access(dir.c_str(), W_OK) != 0) throw InputError(path.string(), "", "output directory is not writable");
  if (fs::is_directory(path, ec)) throw InputError(path.string(), "", "output path is a directory");
  // The temporary keeps the extension: some writers choose the format from it.
  const fs::path temp = dir / ("." + path.stem().string() + ".tmp" + std::to_string(::getpid()) + "_" +
                               std::to_string(counter++) + path.extension().string());
  try {
    write(temp.string());
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw InputError(path.string(), "", "cannot write: " + ec.message());
  }
}

void write_file_atomically(const std::filesystem::path& path, const std::string& contents) {
  write_atomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    out << contents;
    out.close();
    if (!out) throw InputError(path.string(), "", "cannot write file");
  });
}

}  // namespace obscura
