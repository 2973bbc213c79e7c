list(APPEND OBSCURA_SOURCES
  src/core/atomic_file.cpp
)
