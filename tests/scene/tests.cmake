obscura_test(mesh_import_tests scene/mesh_import_test.cpp scene/ply_reader_test.cpp scene/mesh_file_limits_test.cpp
  scene/gltf_animation_test.cpp)
# The lying-file tests read the fuzzing finding they replay from fuzz/regressions.
target_compile_definitions(mesh_import_tests PRIVATE OBSCURA_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz")
obscura_test(scene_json_tests scene/scene_json_test.cpp scene/builtin_scenes_test.cpp scene/animation_test.cpp)
# Runs the obscura binary too (info, render and bake must report one IA).
obscura_test(mesh_ambient_tests scene/mesh_file_ambient_test.cpp)
add_dependencies(mesh_ambient_tests obscura)
