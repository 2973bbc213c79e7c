// What the fuzzers found, one test per finding, each asserting the answer the fixed reader gives
// (the replay in fuzz_regression_test.cpp only asserts that nothing crashes).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <unistd.h>

#include "bake/bake_checkpoint.h"
#include "core/error.h"
#include "image/image_io.h"
#include "image/texture.h"
#include "render/settings.h"

namespace obscura {
namespace {

std::string regression(const std::string& reader, const std::string& name) {
  return std::string(OBSCURA_FUZZ_DIR) + "/regressions/" + reader + "/" + name;
}

// The message of the InputError `read` throws, or "" if it throws none.
template <typename Read>
std::string refusal(Read read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// image: an EXR header whose data window (1048579 x 2 pixels of 21 channels) needs 1.3 GB of
// buffers, in 1819 bytes; OpenEXR allocated them and read for 2 s (10 s under ASan) before
// finding the data missing.
TEST(FuzzFindings, ExrDataWindowLargerThanTheFileCanHold) {
  const std::string path = regression("image", "timeout-exr-window-1048579x2-18-channels-in-1819-bytes.exr");
  const std::string message = refusal([&] { read_image(path); });
  EXPECT_NE(message.find("EXR data window of 1048579 x 2 pixels"), std::string::npos) << message;
  EXPECT_NE(message.find("cannot be stored in a file of 1819 bytes"), std::string::npos) << message;
}

// image: an EXR header (186 bytes) whose fourth attribute declares 846753634 bytes; OpenEXR
// allocated the declared size before reading the value (1.6 s of CPU per input under ASan; a
// 1 GB string attribute took 4 s without it, tests/image). Sizes are checked against the file first.
TEST(FuzzFindings, ExrAttributeLargerThanTheFile) {
  const std::string path = regression("image", "timeout-exr-attribute-846753634-bytes-in-186-bytes.exr");
  const std::string message = refusal([&] { read_image(path); });
  EXPECT_NE(message.find("EXR attribute 'displayWin' (dow) at byte 186 declares 846753634 bytes, but the file has 0 left"),
            std::string::npos) << message;
}

// image: a box2i attribute declaring 272 bytes: OpenEXR reads the type's 16 and parses the rest of
// the value as further attributes, one of which declared a huge unknown-type value (over 0.1 s
// per input under ASan). A fixed-size type must declare its own size.
TEST(FuzzFindings, ExrFixedSizeAttributeDeclaringAnotherSize) {
  const std::string path = regression("image", "slow-exr-box2i-declaring-272-bytes.exr");
  const std::string message = refusal([&] { read_image(path); });
  EXPECT_NE(message.find("(box2i) at byte 192 declares 272 bytes; the type has 16"), std::string::npos) << message;
}

// texture: an uncompressed 24-bit BMP declaring 16515070 x 2 texels in 2036 bytes, within the
// 16384-texels-per-byte allowance meant for PNG; stb_image zero-filled 100 MB, then 400 MB of
// texels were converted (1 s, 13 s under ASan).
TEST(FuzzFindings, BmpDeclaringMoreTexelsThanItsBytesCanHold) {
  const std::string message = refusal([] { load_texture(regression("texture", "timeout-bmp-16515070x2-in-2036-bytes.bmp")); });
  EXPECT_NE(message.find("texture header declares 16515070x2 texels, more than a 2036-byte file can hold"),
            std::string::npos) << message;
}

// settings: {"width": 1e12} in a scene's render block cast 1e12 to uint32_t (undefined; in
// practice 3567587328 pixels), -3 wrapped to 4294967293 and 2.5 truncated to 2. Counts are now
// whole numbers in range or an error naming the key.
TEST(FuzzFindings, SettingsCountsOutOfRangeAreRefusedNamingTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"width": 1e12})", "key /render/width: must be a whole number from 0 to 4294967295"},
      {R"({"spp": -3})", "key /render/spp: must be a whole number"},
      {R"({"max_depth": 2.5})", "key /render/max_depth: must be a whole number"},
      {R"({"seed": 1e20})", "key /render/seed: must be a whole number from 0 to 18446744073709551615"},
      {R"({"threads": "4"})", "key /render/threads: must be a whole number"},
  };
  for (const auto& [text, expected] : cases) {
    RenderSettings s;
    const std::string message = refusal([&] { read_settings(nlohmann::json::parse(text), "/render", "scene.json", s); });
    EXPECT_NE(message.find(std::string("scene.json: ") + expected), std::string::npos) << text << ": " << message;
  }
  ObscuranceSettings o;
  EXPECT_NE(refusal([&] { read_settings(nlohmann::json::parse(R"({"sparse": {"spacing": -1e20}})"), "/obscurance", "s.json", o); })
                .find("key /obscurance/sparse/spacing: must be a whole number"),
            std::string::npos);
  RenderSettings whole;
  read_settings(nlohmann::json::parse(R"({"spp": 16.0, "seed": 18446744073709551615})"), "/render", "s.json", whole);
  EXPECT_EQ(whole.spp, 16u);
  EXPECT_EQ(whole.seed, 18446744073709551615ull);
}

// settings: a colour given as one number skipped the range check that [r, g, b] had, so
// "average_reflectivity": 7.7e46 read as an infinite Rave and -1 as a negative IA, which
// to_json then wrote as arrays that no longer read back.
TEST(FuzzFindings, SettingsColoursBeyondFloatOrNegativeAreRefusedAsNumbersToo) {
  for (const char* text : {R"({"average_reflectivity": 7.7e46})", R"({"ambient_intensity": -1})",
                           R"({"open_ambient": [1, 2, 1e39]})", R"({"ambient_intensity": [0.5, -0.1, 0.5]})"}) {
    ObscuranceSettings o;
    const std::string message = refusal([&] { read_settings(nlohmann::json::parse(text), "/obscurance", "s.json", o); });
    EXPECT_NE(message.find("colour components must be finite and >= 0"), std::string::npos) << text << ": " << message;
  }
  ObscuranceSettings o;
  read_settings(nlohmann::json::parse(R"({"ambient_intensity": 0.25, "average_reflectivity": [0.1, 0.2, 0.3]})"),
                "/obscurance", "s.json", o);
  EXPECT_EQ(*o.ambient_intensity, Rgb(0.25f));
  EXPECT_EQ(*o.average_reflectivity, Rgb(0.1f, 0.2f, 0.3f));
}

// checkpoint: a checkpoint of a bake with no elements (no chunks) read its empty chunk list
// with memcpy into an empty vector's null data(), undefined even for 0 bytes. Only UBSan sees
// it (scripts/test --sanitize, which also replays the finding in fuzz_regression_test).
TEST(FuzzFindings, CheckpointWithoutChunksLoads) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("obscura_empty_" + std::to_string(::getpid()) + ".ckpt")).string();
  BakeCheckpoint saved;
  saved.fingerprint = 7;
  saved.chunk_size = 4;
  BakeValues values;
  values.resize(0, false);
  save_checkpoint(path, saved, values);
  BakeCheckpoint loaded = saved;
  BakeValues into;
  into.resize(0, false);
  EXPECT_EQ(refusal([&] { load_checkpoint(path, loaded, into); }), "");
  EXPECT_TRUE(loaded.done.empty());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace obscura
