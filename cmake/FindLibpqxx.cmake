# Finds libpqxx (Debian's libpqxx-dev, 6.4), the C++ client of PostgreSQL that a
# study's PostgreSQL storage uses, and defines the imported target Libpqxx::pqxx
# (with libpq, which it calls). Debian ships it with a pkg-config file only.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PC_Libpqxx QUIET libpqxx)
endif()
find_path(Libpqxx_INCLUDE_DIR NAMES pqxx/pqxx HINTS ${PC_Libpqxx_INCLUDE_DIRS})
find_library(Libpqxx_LIBRARY NAMES pqxx HINTS ${PC_Libpqxx_LIBRARY_DIRS})
find_library(Libpqxx_PQ_LIBRARY NAMES pq HINTS ${PC_Libpqxx_LIBRARY_DIRS})
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Libpqxx
  REQUIRED_VARS Libpqxx_LIBRARY Libpqxx_PQ_LIBRARY Libpqxx_INCLUDE_DIR
  VERSION_VAR PC_Libpqxx_VERSION)
if(Libpqxx_FOUND AND NOT TARGET Libpqxx::pqxx)
  add_library(Libpqxx::pqxx UNKNOWN IMPORTED)
  set_target_properties(Libpqxx::pqxx PROPERTIES
    IMPORTED_LOCATION "${Libpqxx_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${Libpqxx_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${Libpqxx_PQ_LIBRARY}")
endif()
mark_as_advanced(Libpqxx_INCLUDE_DIR Libpqxx_LIBRARY Libpqxx_PQ_LIBRARY)
