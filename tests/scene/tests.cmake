obscura_test(mesh_import_tests scene/mesh_import_test.cpp)
obscura_test(scene_json_tests scene/scene_json_test.cpp scene/builtin_scenes_test.cpp)
