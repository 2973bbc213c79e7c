// The PLY reader on files written here by hand: every encoding, the attributes obscura reads, the
// shapes faces come in, and the damaged headers and data it must refuse with a message naming
// the file and the line or byte.
#include "scene/ply_reader.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"

namespace obscura {
namespace {

const char* const kFile = "test.ply";

PlyMesh parse(const std::string& bytes, Warnings* warnings = nullptr) {
  Warnings local;
  return parse_ply(bytes, kFile, warnings ? *warnings : local);
}

// The message of the InputError parse() throws, or "" if it does not.
std::string error_of(const std::string& bytes) {
  try {
    parse(bytes);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile);
    return e.what();
  }
  return "";
}

std::string warnings_text(const Warnings& w) {
  std::string all;
  for (const auto& line : w.summary()) all += line + "\n";
  return all;
}

template <typename T>
void append_big_endian(std::string& out, T value) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  for (size_t i = sizeof(T); i-- > 0;) out += static_cast<char>(b[i]);
}
template <typename T>
void append_little_endian(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

const char* const kTriangleHeader =
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(PlyReader, AsciiQuadIsSplitIntoTwoTrianglesAndExtraPropertiesAreIgnored) {
  const PlyMesh ply = parse(
      "ply\r\nformat ascii 1.0\r\ncomment a comment\r\nobj_info anything\r\nelement vertex 4\r\n"
      "property float x\r\nproperty float y\r\nproperty float z\r\nproperty uchar red\r\nproperty float confidence\r\n"
      "element face 1\r\nproperty list uchar int vertex_indices\r\nproperty int flags\r\nend_header\r\n"
      "0 0 0 255 1\r\n1 0 0 0 1\r\n1 1 0 0 0.5\r\n0 1 0 10 +1e0\r\n4 0 1 2 3 7\r\n");
  ASSERT_EQ(ply.mesh.positions.size(), 4u);
  EXPECT_EQ(ply.mesh.positions[2], Vec3(1, 1, 0));
  EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_TRUE(ply.mesh.normals.empty());
  EXPECT_TRUE(ply.mesh.uvs.empty());
}

TEST(PlyReader, BigAndLittleEndianReadTheSameMesh) {
  // doubles and shorts big endian, floats and uints little endian: the same triangle and normals
  std::string big = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                    "property double z\nproperty short nx\nproperty short ny\nproperty short nz\n"
                    "element face 1\nproperty list ushort uint vertex_indices\nend_header\n";
  std::string little = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                       "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  const double p[3][3] = {{0.5, -2, 3}, {4, 5.25, 6}, {-7, 8, 9.75}};
  for (const auto& v : p) {
    for (double c : v) append_big_endian(big, c);
    for (int16_t n : {0, 0, 1}) append_big_endian(big, n);
    for (double c : v) append_little_endian(little, float(c));
    for (float n : {0.0f, 0.0f, 1.0f}) append_little_endian(little, n);
  }
  append_big_endian(big, uint16_t(3));
  append_little_endian(little, uint8_t(3));
  for (uint32_t i : {2u, 0u, 1u}) append_big_endian(big, i), append_little_endian(little, i);
  const PlyMesh a = parse(big), b = parse(little);
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.positions[1], Vec3(4, 5.25f, 6));
  EXPECT_EQ(a.mesh.normals, b.mesh.normals);
  ASSERT_EQ(a.mesh.normals.size(), 3u);
  EXPECT_EQ(a.mesh.normals[0], Vec3(0, 0, 1));
  EXPECT_EQ(a.mesh.indices, (std::vector<uint32_t>{2, 0, 1}));
  EXPECT_EQ(a.mesh.indices, b.mesh.indices);
}

TEST(PlyReader, VertexTextureCoordinatesUnderEachCommonName) {
  for (const auto& [u, v] : {std::pair{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}}) {
    const PlyMesh ply = parse(std::string("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                          "property float z\nproperty float ") +
                              u + "\nproperty float " + v +
                              "\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 0.25\n3 0 1 2\n");
    ASSERT_EQ(ply.mesh.uvs.size(), 3u) << u;
    EXPECT_EQ(ply.mesh.uvs[2].y, 0.25f) << u;
    EXPECT_EQ(ply.mesh.uvs[1].x, 1.0f) << u;
  }
}

TEST(PlyReader, PerFaceTexcoordsGiveEveryCornerItsOwnVertex) {
  const PlyMesh ply = parse(
      "ply\nformat ascii 1.0\ncomment TextureFile  wood grain.png \nelement vertex 4\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\n"
      "property list uchar float texcoord\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
      "3 0 1 2 6 0 0 1 0 1 1\n3 0 2 3 6 0.5 0.5 1 1 0 1\n");
  EXPECT_EQ(ply.texture_file, "wood grain.png");
  ASSERT_EQ(ply.mesh.positions.size(), 6u);
  ASSERT_EQ(ply.mesh.uvs.size(), 6u);
  EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(ply.mesh.positions[3], Vec3(0, 0, 0));  // vertex 0 again, with the second face's uv
  EXPECT_EQ(ply.mesh.uvs[3].x, 0.5f);
  EXPECT_EQ(ply.mesh.uvs[0].x, 0.0f);
}

TEST(PlyReader, TriangleStripsRestartAtMinusOneAndAlternateWinding) {
  const PlyMesh ply = parse(
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\nproperty float z\n"
      "element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 2 0\n1 2 0\n9 0 1 2 3 -1 2 3 4 5\n");
  // 0 1 2 3: (0 1 2), (2 1 3); restart; 2 3 4 5: (2 3 4), (4 3 5). Every triangle faces +z.
  EXPECT_EQ(ply.mesh.indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5}));
  for (size_t t = 0; t < ply.mesh.triangle_count(); ++t) {
    const Vec3 a = ply.mesh.positions[ply.mesh.indices[3 * t]], b = ply.mesh.positions[ply.mesh.indices[3 * t + 1]],
               c = ply.mesh.positions[ply.mesh.indices[3 * t + 2]];
    EXPECT_GT(cross(b - a, c - a).z, 0) << "triangle " << t;
  }
}

TEST(PlyReader, ShortFacesAndOtherElementsAreSkippedWithAWarning) {
  Warnings warnings;
  const PlyMesh ply = parse(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
      "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 1\n1 2\n3 0 1 2\n2 0 1\n0\n",
      &warnings);
  EXPECT_EQ(ply.mesh.triangle_count(), 1u);
  const std::string text = warnings_text(warnings);
  EXPECT_NE(text.find("2 PLY faces with fewer than 3 vertices skipped"), std::string::npos) << text;
  EXPECT_NE(text.find("element 'edge'"), std::string::npos) << text;
}

TEST(PlyReader, IndicesThatCannotBeVerticesAreLeftOutOfRangeForCleaning) {
  const PlyMesh ply = parse(std::string("ply\nformat ascii 1.0\n") + kTriangleHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2.5\n");
  ASSERT_EQ(ply.mesh.indices.size(), 3u);
  EXPECT_EQ(ply.mesh.indices[0], 0u);
  EXPECT_GE(ply.mesh.indices[1], ply.mesh.positions.size());
  EXPECT_GE(ply.mesh.indices[2], ply.mesh.positions.size());
}

TEST(PlyReader, DamagedHeadersAreRefusedNamingTheLine) {
  const std::string tail = "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  const std::pair<std::string, std::string> cases[] = {
      {"plx\nformat ascii 1.0\n" + tail, "line 1: not a PLY file"},
      {"ply\nformat ascii 2.0\n" + tail, "line 2: unsupported PLY version '2.0'"},
      {"ply\nformat binary_middle_endian 1.0\n" + tail, "line 2: unknown PLY format 'binary_middle_endian'"},
      {"ply\nformat ascii 1.0\nelement vertex -3\n", "line 3: element count '-3' is not a non-negative integer"},
      {"ply\nformat ascii 1.0\nelement vertex 99999999999999999999\n", "line 3: element count"},
      {"ply\nformat ascii 1.0\nproperty float x\n", "line 3: 'property' before any 'element'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\n", "line 4: unknown property type 'flaot'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\n", "line 4: list count type 'float'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\n", "line 5: property 'x' declared twice"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n", "element 'vertex' has no property 'z'"},
      {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty list uchar float z\nend_header\n", "property 'z' of element 'vertex' must not be a list"},
      {"ply\nformat ascii 1.0\nelement face 0\nproperty int vertex_indices\nend_header\n", "property 'vertex_indices' must be a list"},
      {"ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int corners\nend_header\n", "element 'face' has no property 'vertex_indices'"},
      {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n", "the header has no 'end_header' line"},
      {"ply\n" + tail, "'element' before the 'format' line"},
      {"ply\nformat ascii 1.0\nformat ascii 1.0\n", "a second 'format' line"},
      {"ply\nformat ascii 1.0\nend_header\n", "no 'vertex' element"},
      {"ply\nformat ascii 1.0\nelemnt vertex 3\n", "line 3: unknown header line 'elemnt'"},
      {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nelement vertex 0\n", "line 5: a second 'vertex' element"},
  };
  for (const auto& [text, expected] : cases)
    EXPECT_NE(error_of(text).find(expected), std::string::npos) << "expected '" << expected << "', got '" << error_of(text) << "'";
}

TEST(PlyReader, DamagedDataIsRefusedNamingTheLineOrByte) {
  const std::string ascii = std::string("ply\nformat ascii 1.0\n") + kTriangleHeader;
  EXPECT_NE(error_of(ascii + "0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n").find("line 11: 'zero' is not a number (in element 'vertex' 1 of 3)"),
            std::string::npos) << error_of(ascii + "0 0 0\n1 0 zero\n");
  EXPECT_NE(error_of(ascii + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n").find("the file ends early (in element 'face' 0 of 1)"),
            std::string::npos);
  EXPECT_NE(error_of(ascii + "0 0 0\n1 0 0\n0 1 0\n2.5 0 1\n").find("list length 2.5"), std::string::npos);
  // Binary: the fixed parts of every item are checked against the file's size before reading,
  // so only lists can run out: here the texcoord list's count is missing.
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                       "property list uchar float texcoord\nend_header\n";
  const size_t header = binary.size();
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) append_little_endian(binary, c);
  append_little_endian(binary, uint8_t(3));
  for (int32_t i : {0, 1, 2}) append_little_endian(binary, i);
  const std::string message = error_of(binary);
  EXPECT_NE(message.find("byte " + std::to_string(header + 36 + 13) + ": the file ends early (in element 'face' 0 of 1)"),
            std::string::npos) << message;
}

// The declared counts are checked against the bytes after the header before anything is read or
// allocated: the lying headers of issue 10 (a few hundred bytes declaring 10^9 vertices).
TEST(PlyReader, DeclaredCountsBeyondTheDataAreRefusedBeforeReading) {
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
                       "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) append_little_endian(binary, 0.0f);
  std::string message = error_of(binary);
  EXPECT_NE(message.find("line 3: the header declares 1000000000 'vertex' items, which need at least 12000000000 bytes, "
                         "but only 36 bytes follow the header"),
            std::string::npos) << message;
  message = error_of("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 18446744073709551615\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_NE(message.find("line 7: the header declares 18446744073709551615 'face' items"), std::string::npos) << message;
  message = error_of("ply\nformat ascii 1.0\nelement junk 5\nend_header\n");
  EXPECT_NE(message.find("element 'junk' declares 5 items but no properties"), std::string::npos) << message;
  // A list whose declared length the rest of the file cannot hold (uint count 4e9).
  std::string list = std::string("ply\nformat binary_little_endian 1.0\n") +
                     "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) append_little_endian(list, 0.0f);
  append_little_endian(list, uint32_t(4000000000u));
  append_little_endian(list, int32_t(0));
  message = error_of(list);
  EXPECT_NE(message.find("list of 4000000000 items does not fit in the 4 bytes left"), std::string::npos) << message;
}

}  // namespace
}  // namespace obscura
