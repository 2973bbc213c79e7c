list(APPEND OBSCURA_SOURCES
  src/geometry/primitives.cpp
  src/geometry/triangle_mesh.cpp
)
