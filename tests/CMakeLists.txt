# one test program, railquake_tests, of every tests/test_*.cpp (unity-built like the libraries:
# a file-local name that clashes with another test file's is a compile error; rename it),
# each GoogleTest case a ctest test run in a process of its own (--gtest_filter), as before.
# one source of a test: ctest -R 'Suite\.' or build/tests/railquake_tests --gtest_filter='Suite.*'
include(GoogleTest)
file(GLOB RAILQUAKE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(railquake_tests ${RAILQUAKE_TEST_SOURCES} $<TARGET_OBJECTS:railquake_allocation_counter>)
target_link_libraries(railquake_tests PRIVATE railquake_lib GTest::gtest GTest::gtest_main)
railquake_unity(railquake_tests)
# the test program's own code at -O1 in Release (the libraries it tests keep the build's -O3):
# it is compiled in every CI run and runs for seconds. no -ffast-math anywhere, so the same
# arithmetic gives the same bits at either level
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(railquake_tests PRIVATE -O1)
endif()
add_dependencies(railquake_tests railquake)
gtest_discover_tests(railquake_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)

# the rooms: no include of a higher layer's header (the link check is CMakeLists.txt's
# layer_link_* executables, built with everything)
add_test(NAME layer_includes
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)

# the reader fuzz targets (tests/fuzz/README or docs/fuzz.md)
add_subdirectory(fuzz)
