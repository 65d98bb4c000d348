# Google Benchmark programs. bench/run_report.sh builds them, runs them and writes
# docs/performance.md.
function(shoal_add_bench target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} benchmark::benchmark)
endfunction()

foreach(name oscillators field freefem engine render)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake")
  endif()
endforeach()
