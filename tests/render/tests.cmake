obscura_test(render_tests render/render_test.cpp render/light_shooting_test.cpp render/ambient_field_test.cpp render/nondiffuse_render_test.cpp
             render/sparse_test.cpp render/image_regression_test.cpp render/glossy_render_test.cpp)
obscura_test(light_animation_reuse_tests render/light_animation_reuse_test.cpp)
obscura_test(camera_reuse_tests render/reprojection_test.cpp render/camera_obscurance_reuse_test.cpp
             render/path_reuse_test.cpp)
