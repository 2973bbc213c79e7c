// Finding a scene object by name in tests (a failure, and index 0, when there is none).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "scene/scene.h"

namespace obscura::testing {

inline uint32_t object_named(const Scene& scene, const std::string& name) {
  for (uint32_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].name == name) return i;
  ADD_FAILURE() << "no object " << name;
  return 0;
}

}  // namespace obscura::testing
