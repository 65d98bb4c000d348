# GoogleTest suites, mirroring the source folders. Each registers with CTest through
# gtest_discover_tests, so `ctest` lists every TEST by name.
function(shoal_add_test target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120
    PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE;OMP_NUM_THREADS=2;OPENBLAS_NUM_THREADS=1"
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

foreach(dir common oscillators field engine render tools batch)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
