list(APPEND OBSCURA_SOURCES
  src/image/tone_map.cpp
  src/image/image.cpp
  src/image/texture.cpp
  src/image/image_io.cpp
  src/image/png_io.cpp
  src/image/exr_io.cpp
  src/image/image_diff.cpp
)
