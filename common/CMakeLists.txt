add_library(shoal_common
  error.cc
  atomic_file.cc
  number_format.cc
)
target_include_directories(shoal_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(shoal_common PUBLIC SHOAL_VERSION="${PROJECT_VERSION}")
target_link_libraries(shoal_common PUBLIC fmt::fmt)
