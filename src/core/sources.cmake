list(APPEND OBSCURA_SOURCES
  src/core/atomic_file.cpp
  src/core/json_keys.cpp
)
