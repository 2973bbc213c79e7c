list(APPEND OBSCURA_SOURCES
  src/geometry/lobes.cpp
  src/geometry/phong_lobe.cpp
  src/geometry/primitives.cpp
  src/geometry/triangle_mesh.cpp
)
