cmake_minimum_required(VERSION 3.22)
project(obscura VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OBSCURA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OBSCURA_BUILD_TESTS "Build the test suite" ON)
option(OBSCURA_BUILD_BENCH "Build the benchmarks" ON)

# Math functions never report through errno here; without this, GCC keeps a branch per sqrt and
# cannot vectorise the direction loops. (Not -ffast-math: results are unchanged.)
add_compile_options(-fno-math-errno)
# No fused multiply-adds formed behind our back: the hot loops compiled for AVX2 / AVX-512 too
# (target_clones) must compute the same bits as the baseline, so results never depend on the CPU.
add_compile_options(-ffp-contract=off)

if(OBSCURA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)

# The core library: one source list per subsystem, in pipeline order (layers only point down).
set(OBSCURA_SOURCES)
foreach(subsystem core image geometry scene accel sampling obscurance render bake study)
  include(src/${subsystem}/sources.cmake)
endforeach()
add_library(obscura_lib STATIC ${OBSCURA_SOURCES})
target_include_directories(obscura_lib PUBLIC src)
target_include_directories(obscura_lib PRIVATE ${STB_INCLUDE_DIR})
target_compile_options(obscura_lib PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
target_link_libraries(obscura_lib
  PUBLIC embree TBB::tbb nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp OpenEXR::OpenEXR PNG::PNG ${STB_LIBRARY})

include(src/cli/sources.cmake)
add_executable(obscura ${OBSCURA_CLI_SOURCES})
target_link_libraries(obscura PRIVATE obscura_lib CLI11::CLI11)
target_compile_options(obscura PRIVATE -Wall -Wextra)

if(OBSCURA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OBSCURA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(OBSCURA_FUZZ)
  add_subdirectory(fuzz)
endif()
