obscura_test(bake_atlas_tests bake/atlas_test.cpp)
# The whole executable once more under a lower-case name, so that `ctest -R atlas` finds it (test
# names are matched case-sensitively and gtest's are Atlas.*).
add_test(NAME bake_atlas_all COMMAND bake_atlas_tests)
