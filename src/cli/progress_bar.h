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

 private:
  void run();
  const Progress& progress_;
  std::string label_;
  bool enabled_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Installs a SIGINT/SIGTERM handler that sets `progress.cancel` (a second Ctrl-C kills).
void cancel_on_interrupt(Progress& progress);

}  // namespace obscura::cli
