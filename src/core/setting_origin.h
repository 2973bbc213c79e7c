// Where a setting was given, so that one validate() names a bad value as the user wrote it: the
// key of a scene file's settings block ("scene.json: key /render/spp: must be at least 1") or the
// command-line option ("--spp: must be at least 1"). The checks are the same either way.
#pragma once

#include <string>

#include "core/error.h"

namespace obscura {

struct SettingOrigin {
  std::string file;                  // the scene file; empty: the command line
  std::string block;                 // the settings block's key path in the file ("/render")
  std::string option_prefix = "--";  // on the command line, the option is this plus its name

  // The error about the setting spelt `key` in the file and `option` (after the prefix) on the
  // command line.
  InputError error(const std::string& key, const std::string& option, const std::string& message) const {
    if (file.empty()) return InputError("", option_prefix + option, message);
    return InputError(file, "key " + block + "/" + key, message);
  }
  // Where the setting was given, in the same words ("--spp", "scene.json: key /render/spp").
  std::string name(const std::string& key, const std::string& option) const {
    return file.empty() ? option_prefix + option : file + ": key " + block + "/" + key;
  }
  // The origin of a block nested at `key` (/obscurance/sparse), whose options start `option_prefix`.
  SettingOrigin nested(const std::string& key, const std::string& prefix) const {
    return {file, block + "/" + key, prefix};
  }
};

}  // namespace obscura
