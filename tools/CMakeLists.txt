# The `shoal` program. Each subcommand is one tools/cmd_<name>.cc that registers itself;
# list it here by name.
add_executable(shoal
  main.cc
)
target_include_directories(shoal PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(shoal PRIVATE shoal_common CLI11::CLI11 fmt::fmt)
foreach(lib shoal_oscillators shoal_field shoal_engine shoal_render)
  if(TARGET ${lib})
    target_link_libraries(shoal PRIVATE ${lib})
  endif()
endforeach()
