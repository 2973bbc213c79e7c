// Writes a file through a temporary sibling and a rename, so a failed or interrupted write never
// leaves a half-written output under the final name.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace obscura {

// Calls `write(temp_path)`, then renames temp_path to `path`. On any exception the temporary file
// is removed and the exception propagates. Throws InputError if the directory is not writable.
void write_atomically(const std::filesystem::path& path, const std::function<void(const std::string& temp_path)>& write);

// Convenience for text and binary blobs.
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace obscura
