// Collects warnings by category so a problem repeated a million times is reported once, with a count.
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace obscura {

class Warnings {
 public:
  Warnings() = default;
  // Movable so scenes can be returned by value, copyable so a scene's frame can be a copy of it
  // (scene/scene_at_frame.h); the mutex itself is never moved or copied.
  Warnings(Warnings&& o) noexcept : entries_(std::move(o.entries_)) {}
  Warnings& operator=(Warnings&& o) noexcept {
    entries_ = std::move(o.entries_);
    return *this;
  }
  Warnings(const Warnings& o) : entries_(o.copy_entries()) {}
  Warnings& operator=(const Warnings& o) {
    if (this != &o) {
      auto entries = o.copy_entries();
      std::lock_guard<std::mutex> lock(mutex_);
      entries_ = std::move(entries);
    }
    return *this;
  }
  // `category` groups repeats ("degenerate triangles skipped"); `example` names the first instance.
  void add(const std::string& category, const std::string& example, size_t count = 1) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& entry = entries_[category];
    if (entry.count == 0) entry.example = example;
    entry.count += count;
  }
  // One line per category: "12 degenerate triangles skipped (first: mesh.obj face 7)".
  std::vector<std::string> summary() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> lines;
    for (const auto& [category, e] : entries_)
      lines.push_back(std::to_string(e.count) + " " + category + (e.example.empty() ? "" : " (first: " + e.example + ")"));
    return lines;
  }
  bool empty() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.empty();
  }

 private:
  struct Entry {
    size_t count = 0;
    std::string example;
  };
  std::map<std::string, Entry> copy_entries() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_;
  }
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace obscura
