#include "bake/bake_job.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/error.h"

namespace obscura {

namespace {

using Clock = std::chrono::steady_clock;

// Writes the chunks finished so far every `interval` while the workers go on. A chunk's values
// are written once, before its flag is set (release), and never again, so a save that sees the
// flag (acquire) reads values no thread is writing.
class CheckpointSaver {
 public:
  CheckpointSaver(const std::string& path, const BakeCheckpoint& base,
                  const std::vector<std::atomic<uint8_t>>& finished, const BakeValues& values, double interval)
      : path_(path),
        base_(base),
        finished_(finished),
        values_(values),
        interval_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(interval >= kMinCheckpointInterval ? interval : kMinCheckpointInterval))) {
    saved_count_ = size_t(std::count(base.done.begin(), base.done.end(), uint8_t(1)));  // what the file holds
    thread_ = std::thread([this] { run(); });
  }
  ~CheckpointSaver() { stop(); }

  // Ends the saver (waiting for a save in progress) and rethrows the error of a failed save.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  bool failed() const { return failed_.load(std::memory_order_relaxed); }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }
  uint32_t saves() const { return saves_; }

  // A snapshot of the finished chunks (the base's plus this run's), saved atomically.
  void save_now() {
    BakeCheckpoint snapshot = base_;
    size_t count = 0;
    for (size_t c = 0; c < snapshot.done.size(); ++c) {
      if (finished_[c].load(std::memory_order_acquire)) snapshot.done[c] = 1;
      count += snapshot.done[c];
    }
    if (count == saved_count_) return;  // nothing new: the file already says this
    save_checkpoint(path_, snapshot, values_);
    saved_count_ = count;
    ++saves_;
  }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (wake_.wait_for(lock, interval_, [this] { return stopping_; })) return;
      lock.unlock();
      try {
        save_now();
      } catch (...) {
        error_ = std::current_exception();
        failed_ = true;
        return;
      }
      lock.lock();
    }
  }

  const std::string& path_;
  const BakeCheckpoint& base_;
  const std::vector<std::atomic<uint8_t>>& finished_;
  const BakeValues& values_;
  const Clock::duration interval_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::atomic<bool> failed_{false};
  std::exception_ptr error_;
  size_t saved_count_ = 0;  // finished chunks in the last save
  uint32_t saves_ = 0;
  std::thread thread_;
};

}  // namespace

uint32_t chunk_size_for(size_t elements) {
  return static_cast<uint32_t>(std::clamp<size_t>((elements + 1023) / 1024, 1, 256));
}

BakeRunStats run_bake(const Baker& baker, BakeValues& values, const BakeJobOptions& options, Progress* progress) {
  const auto start = Clock::now();
  const std::clock_t cpu_start = std::clock();
  const size_t n = baker.element_count();
  const size_t chunk_size = options.chunk_size > 0 ? options.chunk_size : chunk_size_for(n);
  const size_t chunks = (n + chunk_size - 1) / chunk_size;
  const auto chunk_end = [&](size_t c) { return std::min(n, (c + 1) * chunk_size); };
  values.resize(n, baker.has_ao());

  BakeCheckpoint checkpoint;
  checkpoint.fingerprint = options.fingerprint.digest();
  checkpoint.parts = options.fingerprint.parts;
  checkpoint.chunk_size = static_cast<uint32_t>(chunk_size);
  checkpoint.done.assign(chunks, 0);
  BakeRunStats stats;
  std::error_code ec;
  if (options.resume && std::filesystem::exists(options.checkpoint, ec)) {
    load_checkpoint(options.checkpoint, checkpoint, values);
    stats.resumed = true;
    for (size_t c = 0; c < chunks; ++c)
      if (checkpoint.done[c]) stats.resumed_elements += chunk_end(c) - c * chunk_size;
  }
  std::vector<size_t> todo;
  for (size_t c = 0; c < chunks; ++c)
    if (!checkpoint.done[c]) todo.push_back(c);
  if (progress) {
    progress->total = n;
    progress->done = stats.resumed_elements;
  }

  std::vector<std::atomic<uint8_t>> finished(chunks);  // this run's chunks, set once their values are in
  std::vector<uint64_t> chunk_rays(chunks, 0);
  std::atomic<bool> never{false};
  const std::atomic<bool>* cancel = progress ? &progress->cancel : &never;
  std::unique_ptr<CheckpointSaver> saver;
  if (!options.checkpoint.empty())
    saver = std::make_unique<CheckpointSaver>(options.checkpoint, checkpoint, finished, values,
                                              options.checkpoint_interval);
  tbb::task_arena arena(options.threads > 0 ? static_cast<int>(options.threads) : tbb::task_arena::automatic);
  arena.execute([&] {
    // One chunk per task, in element order as far as the scheduler allows.
    tbb::parallel_for(tbb::blocked_range<size_t>(0, todo.size(), 1), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t k = r.begin(); k != r.end(); ++k) {
        if (cancel->load(std::memory_order_relaxed) || (saver && saver->failed())) return;
        const size_t c = todo[k];
        bool stopped = false;
        const uint64_t rays = baker.bake_range(c * chunk_size, chunk_end(c), values, cancel, &stopped);
        if (stopped) return;
        chunk_rays[c] = rays;
        finished[c].store(1, std::memory_order_release);
        if (progress) {
          progress->done += chunk_end(c) - c * chunk_size;
          progress->rays += rays;
        }
      }
    });
  });
  if (saver) {
    saver->stop();
    saver->rethrow();
  }
  for (size_t c : todo) {
    if (!finished[c].load(std::memory_order_relaxed)) continue;
    checkpoint.done[c] = 1;
    stats.rays += chunk_rays[c];
  }
  if (cancel->load()) {
    if (saver) saver->save_now();  // everything finished before the workers stopped
    throw Cancelled();
  }
  if (saver) stats.checkpoints_saved = saver->saves();
  stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  stats.cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return stats;
}

}  // namespace obscura
