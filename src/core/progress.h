// How long jobs report progress and learn that they should stop, without the library printing.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

namespace obscura {

// Shared by a job and whoever watches it (the command line's progress bar, a future viewer).
struct Progress {
  std::atomic<uint64_t> done{0};   // work units finished (pixels, texels, vertices)
  std::atomic<uint64_t> total{0};  // work units in the job
  std::atomic<uint64_t> rays{0};   // rays traced so far, for the rate display
  std::atomic<bool> cancel{false}; // set by a signal handler or a UI; jobs stop soon after
};

}  // namespace obscura
