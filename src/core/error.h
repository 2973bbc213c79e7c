// Typed errors. The library throws these; only the command layer prints them and exits.
#pragma once

#include <stdexcept>
#include <string>

namespace obscura {

// Problem with user input: a file, a line in it, or a key path in a JSON document.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, const std::string& message)
      : std::runtime_error(format(file, where, message)), file_(std::move(file)), where_(std::move(where)) {}
  const std::string& file() const { return file_; }
  // "line 12", "key /materials/red/colour", or empty.
  const std::string& where() const { return where_; }

 private:
  static std::string format(const std::string& file, const std::string& where, const std::string& message) {
    std::string s = file;
    if (!where.empty()) s += (s.empty() ? "" : ": ") + where;
    return s.empty() ? message : s + ": " + message;
  }
  std::string file_, where_;
};

// Failure inside a dependency (Embree, OpenEXR, libpng) or the operating system.
class SystemError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The user asked the job to stop (Ctrl-C); nothing was written.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace obscura
