list(APPEND OBSCURA_SOURCES)
list(APPEND OBSCURA_SOURCES src/scene/mesh_import.cpp)
