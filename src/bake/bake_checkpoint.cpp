#include "bake/bake_checkpoint.h"

#include <cstring>
#include <fstream>
#include <iterator>

#include "core/atomic_file.h"
#include "core/error.h"
#include "sampling/hash.h"

namespace obscura {

namespace {

constexpr char kMagic[16] = "obscura-bake-1\n";

uint64_t hash_bytes(uint64_t h, const void* data, size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    uint64_t word;
    std::memcpy(&word, p + i, 8);
    h = hash_combine(h, word);
  }
  uint64_t tail = 0;
  if (size > i) std::memcpy(&tail, p + i, size - i);  // never with a null `data` (empty vectors)
  return hash_combine(h, tail ^ (uint64_t(size - i) << 56));
}

template <typename T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}
template <typename T>
void put_array(std::string& out, const std::vector<T>& v, size_t first, size_t last) {
  out.append(reinterpret_cast<const char*>(v.data() + first), (last - first) * sizeof(T));
}

struct Reader {
  const std::string& path;
  const std::string& bytes;
  size_t offset = 0;
  void read(void* out, size_t size) {
    if (size > bytes.size() - offset) throw InputError(path, "", "checkpoint is truncated");
    if (size == 0) return;  // `out` may be an empty vector's null data(): memcpy(nullptr, p, 0) is undefined
    std::memcpy(out, bytes.data() + offset, size);
    offset += size;
  }
  template <typename T>
  T get() {
    T v;
    read(&v, sizeof(T));
    return v;
  }
};

}  // namespace

uint64_t bake_fingerprint(const Scene& scene, const nlohmann::json& settings, size_t element_count) {
  uint64_t h = hash_combine(0x6f6273637572610aull, element_count);
  const std::string text = settings.dump();
  h = hash_bytes(h, text.data(), text.size());
  for (const SceneObject& o : scene.objects) {
    h = hash_combine(h, o.material);
    h = hash_bytes(h, o.mesh.positions.data(), o.mesh.positions.size() * sizeof(Vec3));
    h = hash_bytes(h, o.mesh.normals.data(), o.mesh.normals.size() * sizeof(Vec3));
    h = hash_bytes(h, o.mesh.indices.data(), o.mesh.indices.size() * sizeof(uint32_t));
  }
  for (const Material& m : scene.materials) {
    const float f[8] = {m.color.r, m.color.g, m.color.b, m.diffuse, m.emission.r, m.emission.g, m.emission.b, m.specular};
    h = hash_bytes(h, f, sizeof f);
  }
  return h;
}

void save_checkpoint(const std::string& path, const BakeCheckpoint& checkpoint, const BakeValues& values) {
  std::string out(kMagic, sizeof kMagic);
  put(out, checkpoint.fingerprint);
  put(out, uint64_t(values.size()));
  put(out, checkpoint.chunk_size);
  put(out, uint8_t(values.ao.empty() ? 0 : 1));
  put(out, uint64_t(checkpoint.done.size()));
  out.append(reinterpret_cast<const char*>(checkpoint.done.data()), checkpoint.done.size());
  for (size_t c = 0; c < checkpoint.done.size(); ++c) {
    if (!checkpoint.done[c]) continue;
    const size_t first = c * checkpoint.chunk_size, last = std::min(values.size(), first + checkpoint.chunk_size);
    put_array(out, values.obscurance, first, last);
    put_array(out, values.std_error, first, last);
    if (!values.ao.empty()) put_array(out, values.ao, first, last);
    put_array(out, values.rays, first, last);
    put_array(out, values.valid, first, last);
  }
  put(out, hash_bytes(0, out.data(), out.size()));  // detects a damaged file
  write_file_atomically(path, out);
}

void load_checkpoint(const std::string& path, BakeCheckpoint& checkpoint, BakeValues& values) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open checkpoint (nothing to resume)");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < sizeof kMagic + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw InputError(path, "", "not an obscura bake checkpoint");
  uint64_t stored_sum;
  std::memcpy(&stored_sum, bytes.data() + bytes.size() - 8, 8);
  if (hash_bytes(0, bytes.data(), bytes.size() - 8) != stored_sum) throw InputError(path, "", "checkpoint is damaged");
  const std::string body = bytes.substr(0, bytes.size() - 8);
  Reader r{path, body, sizeof kMagic};
  const uint64_t fingerprint = r.get<uint64_t>();
  const uint64_t elements = r.get<uint64_t>();
  const uint32_t chunk_size = r.get<uint32_t>();
  const bool has_ao = r.get<uint8_t>() != 0;
  const uint64_t chunks = r.get<uint64_t>();
  if (fingerprint != checkpoint.fingerprint || elements != values.size() || chunk_size != checkpoint.chunk_size ||
      has_ao != !values.ao.empty() || chunks != checkpoint.done.size())
    throw InputError(path, "", "checkpoint was made for another scene or other settings; delete it or bake without --resume");
  std::vector<uint8_t> done(chunks);
  r.read(done.data(), done.size());
  for (size_t c = 0; c < chunks; ++c) {
    if (!done[c]) continue;
    const size_t first = c * chunk_size, last = std::min<size_t>(elements, first + chunk_size), n = last - first;
    r.read(values.obscurance.data() + first, n * sizeof(Rgb));
    r.read(values.std_error.data() + first, n * sizeof(Rgb));
    if (has_ao) r.read(values.ao.data() + first, n * sizeof(float));
    r.read(values.rays.data() + first, n * sizeof(uint32_t));
    r.read(values.valid.data() + first, n * sizeof(uint8_t));
  }
  if (r.offset != body.size()) throw InputError(path, "", "checkpoint has trailing data");
  checkpoint.done = std::move(done);
}

}  // namespace obscura
