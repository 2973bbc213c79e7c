// Runs a bake on the thread pool in chunks of elements, with progress, cancellation and
// checkpoints: a saver writes the finished chunks every `checkpoint_interval` seconds while the
// workers go on, and a resumed bake skips them.
#pragma once

#include <cstdint>
#include <string>

#include "bake/bake_checkpoint.h"
#include "bake/baker.h"
#include "core/progress.h"

namespace obscura {

struct BakeJobOptions {
  uint32_t threads = 0;              // 0: all cores
  std::string checkpoint;            // empty: no checkpoints
  bool resume = false;               // continue from `checkpoint` when the file exists
  double checkpoint_interval = 30;   // seconds between saves (less, or NaN: kMinCheckpointInterval)
  BakeFingerprint fingerprint;       // bake_fingerprint() of the scene and settings
  uint32_t chunk_size = 0;           // elements per unit of work and of checkpointing; 0: chunk_size_for()
};

// Saves closer together than this would only rewrite the file.
inline constexpr double kMinCheckpointInterval = 0.05;

// About 1024 chunks, of 1 to 256 elements: a small bake of slow elements still checkpoints
// element by element. It depends on the element count alone, so every run of a bake, on any
// number of threads, cuts it alike (estimates are grouped within a chunk).
uint32_t chunk_size_for(size_t elements);

struct BakeRunStats {
  double seconds = 0;          // this run's estimation time (wall clock)
  double cpu_seconds = 0;      // the process's CPU time over the same span, all threads
  uint64_t rays = 0;           // rays traced in this run
  size_t resumed_elements = 0; // elements taken from the checkpoint
  bool resumed = false;        // a checkpoint was read (false: `resume` found no file and started afresh)
  uint32_t checkpoints_saved = 0;
};

// Fills `values` (resized here). On cancellation saves the checkpoint (when one is set) and
// throws Cancelled; `values` then holds the finished chunks only. A checkpoint that cannot be
// written stops the bake with its error.
BakeRunStats run_bake(const Baker& baker, BakeValues& values, const BakeJobOptions& options, Progress* progress);

}  // namespace obscura
