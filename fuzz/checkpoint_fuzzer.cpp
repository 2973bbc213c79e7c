// libFuzzer harness for the bake checkpoint reader (see fuzz_targets.h; run with scripts/fuzz).
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  obscura::fuzz::checkpoint(data, size);
  return 0;
}
