// Runs the obscura binary (OBSCURA_BINARY, defined by the test build) and captures its output.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace obscura::testing {

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};

// `args` are passed through the shell after the binary's path.
inline CommandResult run_command(const std::string& program, const std::string& args) {
  const std::string command = program + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, "popen failed"};
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The binary under test: OBSCURA_BINARY, or the environment's OBSCURA_TEST_BINARY when set (to run
// the command tests against another build, e.g. the commit before a fix).
inline std::string obscura_binary() {
  const char* other = std::getenv("OBSCURA_TEST_BINARY");
  return other && *other ? other : OBSCURA_BINARY;
}

inline CommandResult run_obscura(const std::string& args) { return run_command(obscura_binary(), args); }

}  // namespace obscura::testing
