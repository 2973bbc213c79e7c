find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per subsystem keeps link times short and failures easy to place.
function(obscura_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE obscura_lib GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE OBSCURA_BINARY="$<TARGET_FILE:obscura>"
                                             OBSCURA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

foreach(subsystem core image geometry scene accel sampling obscurance render bake study cli fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${subsystem}/tests.cmake)
    include(${subsystem}/tests.cmake)
  endif()
endforeach()
