obscura_test(image_tests
  image/tone_map_test.cpp
  image/texture_test.cpp
  image/image_io_test.cpp
  image/image_diff_test.cpp
)
# Fixtures written directly with libpng (RGBA, 16-bit grey) and OpenEXR (files from other tools).
target_link_libraries(image_tests PRIVATE PNG::PNG OpenEXR::OpenEXR)
