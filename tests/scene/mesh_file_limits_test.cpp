// Mesh files whose structure or declared sizes lie (issue 10 item 5). Each is imported in a child
// process with its address space limited to 2 GiB (not under AddressSanitizer, which needs
// terabytes of it) and killed after 30 s, so a regression costs one child, not the machine: it
// must be refused with an InputError naming the file, in under a second of CPU time.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/mesh_import.h"
#include "support/scratch_dir_test.h"

#if defined(__SANITIZE_ADDRESS__)
#define OBSCURA_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define OBSCURA_TEST_ASAN 1
#endif
#endif

namespace obscura {
namespace {

namespace fs = std::filesystem;

struct ChildImport {
  int signal = 0;          // what killed the child, 0 if it exited
  int exit_code = -1;      // 1: InputError, 0: imported, 2: another exception
  std::string message;     // the exception's message, or "imported"
  double cpu_seconds = 0;  // user + system
};

ChildImport import_in_child(const std::string& path) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
#ifndef OBSCURA_TEST_ASAN
    const rlimit memory{rlim_t(2) << 30, rlim_t(2) << 30};
    setrlimit(RLIMIT_AS, &memory);
#endif
    alarm(30);
    std::string out = "imported";
    int code = 0;
    try {
      Scene scene;
      import_mesh_file(path, {}, scene);
    } catch (const InputError& e) {
      out = e.what(), code = 1;
    } catch (const std::exception& e) {
      out = std::string("not an InputError: ") + e.what(), code = 2;
    }
    [[maybe_unused]] const ssize_t written = write(fds[1], out.data(), out.size());
    _exit(code);
  }
  close(fds[1]);
  ChildImport result;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) result.message.append(buf, size_t(n));
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  result.cpu_seconds = usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  return result;
}

class MeshFileLimitsTest : public obscura::testing::ScratchDirTest {
 protected:
  MeshFileLimitsTest() : ScratchDirTest("mesh_limits") {}

  // The file must be refused quickly, with `expected` in a message that starts with the name of
  // the file at fault (`named`, by default the file itself).
  void expect_refused(const std::string& path, const std::string& expected, std::string named = "") {
    if (named.empty()) named = path;
    const ChildImport r = import_in_child(path);
    EXPECT_EQ(r.signal, 0) << "the import died of signal " << r.signal << " (" << strsignal(r.signal) << ")";
    EXPECT_EQ(r.exit_code, 1) << r.message;
    EXPECT_EQ(r.message.rfind(named, 0), 0u) << r.message;
    EXPECT_NE(r.message.find(expected), std::string::npos) << "expected '" << expected << "' in: " << r.message;
    EXPECT_LT(r.cpu_seconds, 1.0) << r.message;
  }
};

template <typename T>
void append(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// ---- PLY: our own reader, which checks every count against the bytes after the header

TEST_F(MeshFileLimitsTest, BinaryPlyDeclaringABillionVertices) {
  // Issue 10's file: 251 bytes, 10^9 vertices declared, one triangle's worth of data.
  std::string ply = "ply\nformat binary_little_endian 1.0\ncomment one triangle, but the header says otherwise\n"
                    "element vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) append(ply, c);
  append(ply, uint8_t(3));
  for (int32_t i : {0, 1, 2}) append(ply, i);
  ply.resize(251, '\0');
  expect_refused(write("liar.ply", ply),
                 "line 4: the header declares 1000000000 'vertex' items, which need at least 12000000000 bytes");
}

TEST_F(MeshFileLimitsTest, AsciiPlyDeclaringABillionFaces) {
  expect_refused(write("liar.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nelement face 1000000000\nproperty list uchar int vertex_indices\n"
                                   "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                 "line 7: the header declares 1000000000 'face' items");
}

TEST_F(MeshFileLimitsTest, PlyFaceListLongerThanTheFile) {
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) append(ply, c);
  append(ply, uint32_t(0xfffffff0u));
  for (int32_t i : {0, 1, 2}) append(ply, i);
  expect_refused(write("liar.ply", ply), "list of 4294967280 items does not fit in the 12 bytes left");
}

TEST_F(MeshFileLimitsTest, DamagedPlyHeaderThatCrashedAssimp) {
  // fuzz/regressions/mesh_import/crash-assimp-ply-binary-header.ply without the fuzzer's format byte.
  std::ifstream in(std::string(OBSCURA_FUZZ_DIR) + "/regressions/mesh_import/crash-assimp-ply-binary-header.ply",
                   std::ios::binary);
  ASSERT_TRUE(in);
  const std::string bytes(std::istreambuf_iterator<char>(in), {});
  expect_refused(write("fuzzed.ply", bytes.substr(1)), "line 2: unsupported PLY version '0.0'");
}

// ---- glTF: checked before assimp, whose JSON parser recurses once per nesting level

std::string gltf_triangle(const std::string& buffers, const std::string& views, const std::string& accessor_count) {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "buffers": )" +
         buffers + R"(, "bufferViews": )" + views + R"(,
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" +
         accessor_count + R"(, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}]})";
}

TEST_F(MeshFileLimitsTest, GltfNestedTwoHundredThousandDeep) {
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  expect_refused(write("deep.gltf", R"({"asset": {"version": "2.0"}, "extras": )" + deep + "}"),
                 "JSON nested more than 64 levels deep");
}

TEST_F(MeshFileLimitsTest, GltfAccessorCountBeyondItsBufferView) {
  // 36 bytes of data (three zero vertices, base64) declared as 10^9 VEC3 floats.
  const std::string buffers = R"([{"byteLength": 36, "uri": "data:application/octet-stream;base64,)" +
                              std::string(48, 'A') + R"("}])";
  expect_refused(write("liar.gltf", gltf_triangle(buffers, R"([{"buffer": 0, "byteLength": 36}])", "1000000000")),
                 "key /accessors/0: declares 1000000000 3-component values of 4 bytes (at least 12000000000 bytes) "
                 "but bufferViews[0] holds 36");
}

TEST_F(MeshFileLimitsTest, GlbBufferLongerThanItsBinChunk) {
  std::string json = gltf_triangle(R"([{"byteLength": 10000000000}])", R"([{"buffer": 0, "byteLength": 36}])", "3");
  json.resize((json.size() + 3) / 4 * 4, ' ');
  std::string glb = "glTF";
  append(glb, uint32_t(2));
  append(glb, uint32_t(12 + 8 + json.size() + 8 + 36));
  append(glb, uint32_t(json.size()));
  glb += "JSON" + json;
  append(glb, uint32_t(36));
  glb += std::string("BIN\0", 4) + std::string(36, '\0');
  expect_refused(write("liar.glb", glb), "key /buffers/0/byteLength: declares 10000000000 bytes but its data holds 36");
}

// ---- FBX: binary node records and arrays, ascii nesting, checked before assimp

// A binary FBX 7.4 node record: end offset, property count and length, name, properties (each
// already encoded), then the children and the null record that closes them.
struct FbxNode {
  std::string name;
  std::vector<std::string> properties;
  std::vector<FbxNode> children;
};

std::string fbx_bytes(const FbxNode& n, size_t offset) {
  std::string properties;
  for (const std::string& p : n.properties) properties += p;
  std::string children;
  const size_t children_at = offset + 13 + n.name.size() + properties.size();
  for (const FbxNode& c : n.children) children += fbx_bytes(c, children_at + children.size());
  if (!n.children.empty()) children += std::string(13, '\0');
  std::string out;
  append(out, uint32_t(children_at + children.size()));
  append(out, uint32_t(n.properties.size()));
  append(out, uint32_t(properties.size()));
  append(out, uint8_t(n.name.size()));
  return out + n.name + properties + children;
}

std::string fbx_int(int32_t v) {
  std::string p = "I";
  append(p, v);
  return p;
}
std::string fbx_long(int64_t v) {
  std::string p = "L";
  append(p, v);
  return p;
}
std::string fbx_string(const std::string& s) {
  std::string p = "S";
  append(p, uint32_t(s.size()));
  return p + s;
}

const std::string kFbxHeader = std::string("Kaydara FBX Binary  \0\x1a\0", 23) + std::string("\xe8\x1c\0\0", 4);  // 7400

TEST_F(MeshFileLimitsTest, BinaryFbxNestedAHundredThousandDeep) {
  // Node i holds node i+1: record headers all the way down, then the null records closing them.
  constexpr size_t kDepth = 100000;
  std::string fbx = kFbxHeader, closing;
  const size_t record = 13 + 1;
  for (size_t i = 0; i < kDepth; ++i) {
    const size_t inner = kDepth - 1 - i;  // levels below this one
    append(fbx, uint32_t(fbx.size() + record + inner * (record + 13)));
    append(fbx, uint32_t(0));
    append(fbx, uint32_t(0));
    append(fbx, uint8_t(1));
    fbx += 'a';
  }
  for (size_t i = 0; i + 1 < kDepth; ++i) fbx += std::string(13, '\0');
  fbx += std::string(13, '\0');
  expect_refused(write("deep.fbx", fbx), "nodes nested more than 64 levels deep");
}

TEST_F(MeshFileLimitsTest, AsciiFbxNestedTwoHundredThousandDeep) {
  std::string fbx = "; FBX 7.4.0 project file\n";
  for (int i = 0; i < 200000; ++i) fbx += "a: {\n";
  for (int i = 0; i < 200000; ++i) fbx += "}\n";
  expect_refused(write("deep.fbx", fbx), "line 66: nested more than 64 levels deep");
}

TEST_F(MeshFileLimitsTest, BinaryFbxArrayDeclaringMoreValuesThanItsCompressedBytesHold) {
  // A triangle whose vertex array declares 2^29 doubles (4 GiB) in a 12-byte zlib stream.
  std::string vertices = "d";
  append(vertices, uint32_t(1) << 29);
  append(vertices, uint32_t(1));
  append(vertices, uint32_t(12));
  vertices += std::string("\x78\x9c\x63\x60\x00\x00\x00\x02\x00\x01\x00\x00", 12);
  std::string indices = "i";
  append(indices, uint32_t(3));
  append(indices, uint32_t(0));
  append(indices, uint32_t(12));
  for (int32_t i : {0, 1, -3}) append(indices, i);
  const std::vector<FbxNode> top = {
      {"FBXHeaderExtension", {}, {{"FBXHeaderVersion", {fbx_int(1003)}, {}}, {"FBXVersion", {fbx_int(7400)}, {}}}},
      {"Objects", {}, {{"Geometry", {fbx_long(100), fbx_string(std::string("tri\0\1Geometry", 14)), fbx_string("Mesh")},
                        {{"Vertices", {vertices}, {}}, {"PolygonVertexIndex", {indices}, {}}}},
                       {"Model", {fbx_long(200), fbx_string(std::string("tri\0\1Model", 11)), fbx_string("Mesh")},
                        {{"Version", {fbx_int(232)}, {}}}}}},
      {"Connections", {}, {{"C", {fbx_string("OO"), fbx_long(200), fbx_long(0)}, {}},
                           {"C", {fbx_string("OO"), fbx_long(100), fbx_long(200)}, {}}}}};
  std::string fbx = kFbxHeader;
  for (const FbxNode& n : top) fbx += fbx_bytes(n, fbx.size());
  fbx += std::string(13, '\0');
  expect_refused(write("liar.fbx", fbx),
                 "array declares 536870912 values (4294967296 bytes), more than its 12 compressed bytes can hold");
}

// ---- OBJ: its MTL libraries, read by assimp too

TEST_F(MeshFileLimitsTest, ObjWhoseMtlHasATextureBeforeAnyMaterial) {
  // Found by the mesh_import fuzzer: assimp applies the map to a material that does not exist.
  const std::string mtl = write("lib.mtl", "# made by hand\nmap_Kd wood.png\nnewmtl wood\nKd 1 1 1\n");
  expect_refused(write("model.obj", "mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl wood\nf 1 2 3\n"),
                 "line 2: 'map_Kd' before the first 'newmtl'", mtl);
}

// ---- formats obscura does not check are not handed to assimp at all

TEST_F(MeshFileLimitsTest, FormatsOutsideTheCheckedListAreRefused) {
  expect_refused(write("tri.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                                  "endloop\nendfacet\nendsolid t\n"),
                 "not a mesh format obscura reads (.obj, .ply, .gltf, .glb, .fbx");
}

}  // namespace
}  // namespace obscura
