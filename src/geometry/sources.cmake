list(APPEND OBSCURA_SOURCES
  src/geometry/triangle_mesh.cpp
)
