list(APPEND OBSCURA_SOURCES)
list(APPEND OBSCURA_SOURCES src/scene/mesh_import.cpp src/scene/mesh_animation.cpp src/scene/mesh_file_checks.cpp src/scene/ply_reader.cpp
  src/scene/percent_decoded.cpp)
list(APPEND OBSCURA_SOURCES
  src/scene/animation.cpp
  src/scene/animation_json.cpp
  src/scene/auto_camera.cpp
  src/scene/builtin_scenes.cpp
  src/scene/demo_scenes.cpp
  src/scene/scene_at_frame.cpp
  src/scene/scene_json.cpp
  src/scene/scene_loader.cpp
)
