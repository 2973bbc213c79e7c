#include "cli/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>

namespace obscura::cli {

namespace {

// The one piece of process-wide state: a signal handler can reach nothing else.
std::atomic<Progress*> g_interruptible{nullptr};

void on_signal(int signal) {
  Progress* p = g_interruptible.load();
  if (p && !p->cancel.load()) {
    p->cancel = true;
    return;
  }
  if (!p) {
    // Before any job can be cancelled (loading, building): nothing has been written yet, so stop
    // here with the message and status a cancelled job gives. write and _exit are signal-safe.
    static const char kMessage[] = "\nobscura: interrupted before the work began; nothing was written\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(130);
  }
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

std::string format_seconds(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) / 60) % 60);
  return buf;
}

}  // namespace

void exit_on_interrupt() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

void cancel_on_interrupt(Progress& progress) {
  g_interruptible = &progress;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

ProgressBar::ProgressBar(const Progress& progress, std::string label, bool force)
    : progress_(progress), label_(std::move(label)), enabled_(force || ::isatty(STDERR_FILENO)) {
  if (enabled_) thread_ = std::thread([this] { run(); });
}

ProgressBar::~ProgressBar() { stop(); }

void ProgressBar::stop() {
  if (!thread_.joinable()) return;
  stop_ = true;
  thread_.join();
  std::fprintf(stderr, "\r\033[2K");
  std::fflush(stderr);
}

void ProgressBar::set_stage(uint64_t index, uint64_t count) {
  stages_ = count > 0 ? count : 1;
  stage_ = index;
}

void ProgressBar::run() {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
    const uint64_t done = progress_.done, total = progress_.total, stage = stage_, stages = stages_;
    const double fraction = (stage + (total ? std::min(1.0, double(done) / total) : 0.0)) / stages;
    const int width = 30, filled = int(fraction * width);
    std::string bar(filled, '#');
    bar.resize(width, '.');
    const double mrays = elapsed > 0 ? progress_.rays / elapsed / 1e6 : 0.0;
    const std::string eta = fraction > 0 ? format_seconds(elapsed * (1 - fraction) / fraction) : "?";
    const std::string label =
        stages > 1 ? label_ + " " + std::to_string(std::min(stage + 1, stages)) + "/" + std::to_string(stages) : label_;
    std::fprintf(stderr, "\r\033[2K%s [%s] %3.0f%%  %.1f Mrays/s  elapsed %s  ETA %s%s", label.c_str(), bar.c_str(),
                 100 * fraction, mrays, format_seconds(elapsed).c_str(), eta.c_str(),
                 progress_.cancel ? "  (stopping)" : "");
    std::fflush(stderr);
  }
}

}  // namespace obscura::cli
