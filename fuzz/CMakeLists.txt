# libFuzzer harnesses, one per file reader (STYLE.md point 14). Added by the top-level CMakeLists
# only with -DOBSCURA_FUZZ=ON and clang; scripts/fuzz configures build/fuzz that way, builds them
# and runs them. The whole library is then compiled with the fuzzer's coverage instrumentation and
# AddressSanitizer + UndefinedBehaviorSanitizer (every UB report aborts, so libFuzzer records it).
option(OBSCURA_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "OBSCURA_FUZZ needs clang with libFuzzer: configure with CC=clang CXX=clang++")
endif()

set(OBSCURA_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_compile_options(obscura_lib PRIVATE -fsanitize=fuzzer-no-link ${OBSCURA_FUZZ_SANITIZE})
target_link_options(obscura_lib INTERFACE -fsanitize=address,undefined)

foreach(reader scene_json mesh_import image texture settings checkpoint)
  add_executable(${reader}_fuzzer ${reader}_fuzzer.cpp lsan_suppressions.cpp)
  target_link_libraries(${reader}_fuzzer PRIVATE obscura_lib)
  target_compile_options(${reader}_fuzzer PRIVATE -fsanitize=fuzzer ${OBSCURA_FUZZ_SANITIZE})
  target_link_options(${reader}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${reader}_fuzzer PRIVATE OBSCURA_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()
