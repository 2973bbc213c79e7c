// Runs a bake on the thread pool in chunks of elements, with progress, cancellation and
// checkpoints: finished chunks are saved every few seconds, and a resumed bake skips them.
#pragma once

#include <cstdint>
#include <string>

#include "bake/baker.h"
#include "core/progress.h"

namespace obscura {

struct BakeJobOptions {
  uint32_t threads = 0;              // 0: all cores
  std::string checkpoint;            // empty: no checkpoints
  bool resume = false;               // continue from `checkpoint`
  double checkpoint_interval = 30;   // seconds between saves
  uint64_t fingerprint = 0;          // bake_fingerprint() of the scene and settings
  uint32_t chunk_size = 256;         // elements per unit of work (and of checkpointing)
};

struct BakeRunStats {
  double seconds = 0;          // this run's estimation time (wall clock)
  double cpu_seconds = 0;      // the process's CPU time over the same span, all threads
  uint64_t rays = 0;           // rays traced in this run
  size_t resumed_elements = 0; // elements taken from the checkpoint
};

// Fills `values` (resized here). On cancellation saves the checkpoint (when one is set) and
// throws Cancelled; `values` then holds the finished chunks only.
BakeRunStats run_bake(const Baker& baker, BakeValues& values, const BakeJobOptions& options, Progress* progress);

}  // namespace obscura
