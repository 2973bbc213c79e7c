// Owns one Embree device. Embree reports errors through a callback; they are recorded here and
// turned into exceptions by `check()`, never thrown through Embree's C frames.
#pragma once

#include <embree3/rtcore.h>

#include <mutex>
#include <string>

namespace obscura {

class EmbreeDevice {
 public:
  // `threads` = 0 lets Embree use every core for builds. `isa` (Embree's names: "sse4.2", "avx2",
  // "avx512"; empty: the best the CPU has) caps the instruction set, so tests and benchmarks can run
  // the code paths of smaller CPUs.
  explicit EmbreeDevice(unsigned threads = 0, const std::string& isa = "");
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice handle() const { return device_; }
  // Throws SystemError naming `what` if Embree reported an error since the last check.
  void check(const std::string& what) const;

 private:
  static void on_error(void* self, RTCError code, const char* message);
  RTCDevice device_ = nullptr;
  mutable std::mutex mutex_;
  mutable std::string first_error_;
};

}  // namespace obscura
