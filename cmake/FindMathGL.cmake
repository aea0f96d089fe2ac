# Finds MathGL 8 (Debian's libmgl-dev), the headless plotting library, and defines
# the imported target MathGL::mgl. Debian's own MathGL2Config.cmake refers to every
# GUI front end (Qt, FLTK, wx), which a headless machine does not install.
find_path(MathGL_INCLUDE_DIR NAMES mgl2/mgl.h)
find_library(MathGL_LIBRARY NAMES mgl)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(MathGL REQUIRED_VARS MathGL_LIBRARY MathGL_INCLUDE_DIR)
if(MathGL_FOUND AND NOT TARGET MathGL::mgl)
  add_library(MathGL::mgl UNKNOWN IMPORTED)
  set_target_properties(MathGL::mgl PROPERTIES IMPORTED_LOCATION "${MathGL_LIBRARY}"
                                               INTERFACE_INCLUDE_DIRECTORIES "${MathGL_INCLUDE_DIR}")
endif()
mark_as_advanced(MathGL_INCLUDE_DIR MathGL_LIBRARY)
