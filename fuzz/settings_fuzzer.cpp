// libFuzzer harness for the settings readers (render, obscurance and sparse blocks) (see fuzz_targets.h; run with scripts/fuzz).
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  obscura::fuzz::settings(data, size);
  return 0;
}
