obscura_test(bake_tests bake/bake_test.cpp)
