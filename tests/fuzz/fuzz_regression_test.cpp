// Replays the fuzzing seeds (fuzz/corpus/<reader>/) and every input the fuzzers found a bug with
// (fuzz/regressions/<reader>/) through the harnesses' entry points with the normal compiler: each
// file must be read or rejected with InputError (the entry points swallow only that), and must not
// crash, which the asan preset checks for memory errors, leaks and undefined behaviour too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_targets.h"

namespace obscura {
namespace {

namespace fs = std::filesystem;

using EntryPoint = void (*)(const uint8_t*, size_t);

// The files of fuzz/<kind>/<reader>/ in name order; README files and dot files are not inputs.
std::vector<fs::path> inputs(const std::string& kind, const std::string& reader) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(OBSCURA_FUZZ_DIR) / kind / reader;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name[0] != '.' && name.rfind("README", 0) != 0) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<uint8_t> bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void replay(const std::string& reader, EntryPoint entry) {
  const auto seeds = inputs("corpus", reader);
  EXPECT_FALSE(seeds.empty()) << "no seeds in " << OBSCURA_FUZZ_DIR << "/corpus/" << reader;
  std::vector<fs::path> all = seeds;
  const auto found = inputs("regressions", reader);
  all.insert(all.end(), found.begin(), found.end());
  for (const fs::path& file : all) {
    SCOPED_TRACE(file.string());
    const std::vector<uint8_t> data = bytes_of(file);
    try {
      entry(data.data(), data.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "threw something other than InputError: " << e.what();
    } catch (...) {
      ADD_FAILURE() << "threw a non-standard exception";
    }
  }
}

TEST(FuzzRegression, SceneJson) { replay("scene_json", fuzz::scene_json); }
TEST(FuzzRegression, MeshImport) { replay("mesh_import", fuzz::mesh_import); }
TEST(FuzzRegression, Image) { replay("image", fuzz::image); }
TEST(FuzzRegression, Texture) { replay("texture", fuzz::texture); }
TEST(FuzzRegression, Settings) { replay("settings", fuzz::settings); }
TEST(FuzzRegression, Checkpoint) { replay("checkpoint", fuzz::checkpoint); }

}  // namespace
}  // namespace obscura
