obscura_test(bake_atlas_tests bake/atlas_test.cpp)
