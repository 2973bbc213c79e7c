obscura_test(bake_tests bake/bake_test.cpp bake/bake_checkpoint_test.cpp bake/atlas_bake_test.cpp bake/bake_cli_test.cpp
             bake/sparse_bake_test.cpp bake/nondiffuse_bake_test.cpp)
obscura_test(moving_object_tests bake/moving_object_bake_test.cpp)
obscura_test(bake_atlas_tests bake/atlas_test.cpp)
obscura_test(bake_animate_cli_tests bake/bake_animate_cli_test.cpp)
add_dependencies(bake_animate_cli_tests obscura)
