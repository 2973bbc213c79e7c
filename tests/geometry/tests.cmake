obscura_test(geometry_tests geometry/primitives_test.cpp geometry/lobes_test.cpp geometry/phong_lobe_test.cpp)
