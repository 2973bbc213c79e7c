// glTF checks for the tests of .glb exports: the Khronos validator (tools/gltf-validator, set up
// by scripts/setup) and a .glb read back by hand (its JSON and binary chunks, float accessors).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/command.h"

namespace obscura::testing {

// tools/gltf-validator, found from the tests' data directory (tests/data).
inline std::string gltf_validator_script() {
  return (std::filesystem::path(OBSCURA_TEST_DATA).parent_path().parent_path() / "tools" / "gltf-validator" /
          "validate.js")
      .string();
}

// No errors and no warnings.
inline void expect_valid_gltf(const std::string& file) {
  const std::string script = gltf_validator_script();
  ASSERT_TRUE(std::filesystem::exists(std::filesystem::path(script).parent_path() / "node_modules" / "gltf-validator"))
      << "the glTF validator is missing: run scripts/setup";
  const auto r = run_command("node", script + " " + file);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json report = nlohmann::json::parse(r.output);
  EXPECT_EQ(report["issues"]["numErrors"], 0) << r.output;
  EXPECT_EQ(report["issues"]["numWarnings"], 0) << r.output;
}

struct Glb {
  nlohmann::json json;
  std::string bin;
  explicit Glb(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    const std::string bytes = s.str();
    uint32_t json_length = 0;
    std::memcpy(&json_length, bytes.data() + 12, 4);
    json = nlohmann::json::parse(bytes.substr(20, json_length));
    bin = bytes.substr(20 + json_length + 8);
  }
  // A bufferView's bytes as T.
  template <class T>
  std::vector<T> view(int index) const {
    const nlohmann::json& v = json["bufferViews"][index];
    std::vector<T> out(v["byteLength"].get<size_t>() / sizeof(T));
    std::memcpy(out.data(), bin.data() + v.value("byteOffset", size_t(0)), out.size() * sizeof(T));
    return out;
  }
  // A float accessor with a bufferView of its own.
  std::vector<float> floats(int accessor) const {
    return view<float>(json["accessors"][accessor]["bufferView"].get<int>());
  }
};

}  // namespace obscura::testing
