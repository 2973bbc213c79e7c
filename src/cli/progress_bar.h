// A terminal progress bar with rate and ETA, drawn from a watcher thread while a job runs.
#pragma once

#include <atomic>
#include <string>
#include <thread>

#include "core/progress.h"

namespace obscura::cli {

class ProgressBar {
 public:
  // Draws only when stderr is a terminal (or `force`), so logs and CI output stay clean.
  ProgressBar(const Progress& progress, std::string label, bool force = false);
  ~ProgressBar();  // stops the watcher and clears the line
  void stop();
  // For jobs made of `count` equal stages (an animation's frames) that reuse one Progress per
  // stage: the bar shows stage `index` + 1 of `count`, and its fraction, rate and ETA are over
  // the whole job. The caller resets progress.done between stages; rays keep adding up.
  void set_stage(uint64_t index, uint64_t count);

 private:
  void run();
  const Progress& progress_;
  std::string label_;
  bool enabled_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> stage_{0}, stages_{1};
  std::thread thread_;
};

// Installs a SIGINT/SIGTERM handler that sets `progress.cancel` (a second Ctrl-C kills).
void cancel_on_interrupt(Progress& progress);
// Installed first thing by main: until a job calls cancel_on_interrupt, Ctrl-C exits 130 at once
// with "interrupted" (nothing is written before a job starts), not by the signal's default kill.
void exit_on_interrupt();

}  // namespace obscura::cli
