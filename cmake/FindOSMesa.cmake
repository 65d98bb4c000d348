# Finds Mesa's off-screen renderer. libOSMesa exports the GL entry points itself, so shoal
# links it alone (never libGL) and compiles with GL_GLEXT_PROTOTYPES. Defines OSMesa::OSMesa.
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
find_library(OSMESA_LIBRARY OSMesa)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OSMesa REQUIRED_VARS OSMESA_LIBRARY OSMESA_INCLUDE_DIR)
if(OSMesa_FOUND AND NOT TARGET OSMesa::OSMesa)
  add_library(OSMesa::OSMesa UNKNOWN IMPORTED)
  set_target_properties(OSMesa::OSMesa PROPERTIES
    IMPORTED_LOCATION "${OSMESA_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OSMESA_INCLUDE_DIR}"
    INTERFACE_COMPILE_DEFINITIONS "GL_GLEXT_PROTOTYPES")
endif()
