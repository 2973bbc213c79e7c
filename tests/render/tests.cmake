obscura_test(render_tests render/render_test.cpp)
