// Writes a file through a temporary sibling and a rename, so a failed or interrupted write never
// leaves a half-written output under the final name; and checks, before any work, that such a
// write can succeed.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace obscura {

// Checks that `path` can be written as write_atomically writes it, by creating and removing a
// temporary file beside it: this catches a missing or read-only directory, a read-only file
// system, /proc and /sys, and a path under a regular file, for root as for anyone. Also refuses a
// path that names a directory or anything else that is not a regular file (a device, a fifo),
// which the rename would replace. Throws SystemError "PATH: cannot write: <strerror>".
// Commands call it for every output before they start the work.
void check_writable(const std::filesystem::path& path);

// Calls `write(temp_path)`, then renames temp_path to `path`. On any exception the temporary file
// is removed and the exception propagates. Throws SystemError (check_writable's, or the rename's)
// when the file cannot be written.
void write_atomically(const std::filesystem::path& path, const std::function<void(const std::string& temp_path)>& write);

// Convenience for text and binary blobs; a failed write is a SystemError with the system's reason.
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace obscura
