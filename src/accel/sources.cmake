list(APPEND OBSCURA_SOURCES
  src/accel/embree_device.cpp
  src/accel/ray_scene.cpp
  src/accel/ray_stream.cpp
)
