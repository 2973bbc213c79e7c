#include "bake/bake_job.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <ctime>
#include <vector>

#include "bake/bake_checkpoint.h"
#include "core/error.h"

namespace obscura {

BakeRunStats run_bake(const Baker& baker, BakeValues& values, const BakeJobOptions& options, Progress* progress) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const std::clock_t cpu_start = std::clock();
  const size_t n = baker.element_count();
  const size_t chunk_size = options.chunk_size > 0 ? options.chunk_size : 256;
  const size_t chunks = (n + chunk_size - 1) / chunk_size;
  values.resize(n, baker.has_ao());

  BakeCheckpoint checkpoint;
  checkpoint.fingerprint = options.fingerprint;
  checkpoint.chunk_size = static_cast<uint32_t>(chunk_size);
  checkpoint.done.assign(chunks, 0);
  BakeRunStats stats;
  if (options.resume) {
    load_checkpoint(options.checkpoint, checkpoint, values);
    for (size_t c = 0; c < chunks; ++c)
      if (checkpoint.done[c]) stats.resumed_elements += std::min(n, (c + 1) * chunk_size) - c * chunk_size;
  }
  std::vector<size_t> todo;
  for (size_t c = 0; c < chunks; ++c)
    if (!checkpoint.done[c]) todo.push_back(c);
  if (progress) {
    progress->total = n;
    progress->done = stats.resumed_elements;
  }

  // Waves of chunks: between waves the finished chunks are stable, so saving needs no locking.
  // A wave is small enough to keep saves frequent and large enough to keep every thread busy.
  const size_t wave = 64;
  std::vector<uint64_t> chunk_rays(chunks, 0);
  std::atomic<bool> never{false};
  const std::atomic<bool>* cancel = progress ? &progress->cancel : &never;
  auto last_save = clock::now();
  tbb::task_arena arena(options.threads > 0 ? static_cast<int>(options.threads) : tbb::task_arena::automatic);
  bool cancelled = false;
  for (size_t w = 0; w < todo.size() && !cancelled; w += wave) {
    const size_t end = std::min(todo.size(), w + wave);
    std::vector<uint8_t> finished(end - w, 0);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(w, end, 1), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k != r.end(); ++k) {
          const size_t c = todo[k];
          bool stopped = false;
          const uint64_t rays =
              baker.bake_range(c * chunk_size, std::min(n, (c + 1) * chunk_size), values, cancel, &stopped);
          if (stopped) return;
          chunk_rays[c] = rays;
          finished[k - w] = 1;
          if (progress) {
            progress->done += std::min(n, (c + 1) * chunk_size) - c * chunk_size;
            progress->rays += rays;
          }
        }
      });
    });
    for (size_t k = w; k < end; ++k) {
      if (finished[k - w]) {
        checkpoint.done[todo[k]] = 1;
        stats.rays += chunk_rays[todo[k]];
      }
    }
    cancelled = cancel->load();
    const bool due = std::chrono::duration<double>(clock::now() - last_save).count() >= options.checkpoint_interval;
    if (!options.checkpoint.empty() && (cancelled || (due && end < todo.size()))) {
      save_checkpoint(options.checkpoint, checkpoint, values);
      last_save = clock::now();
    }
  }
  if (cancelled) throw Cancelled();
  stats.seconds = std::chrono::duration<double>(clock::now() - start).count();
  stats.cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return stats;
}

}  // namespace obscura
