# Debian's SuiteSparse 5.12 ships no CMake config: find CHOLMOD by path.
find_path(SuiteSparseCholmod_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparseCholmod_LIBRARY cholmod)
find_library(SuiteSparseCholmod_CONFIG_LIBRARY suitesparseconfig)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparseCholmod
  REQUIRED_VARS SuiteSparseCholmod_LIBRARY SuiteSparseCholmod_CONFIG_LIBRARY
                SuiteSparseCholmod_INCLUDE_DIR)
if(SuiteSparseCholmod_FOUND AND NOT TARGET SuiteSparse::cholmod)
  add_library(SuiteSparse::cholmod UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::cholmod PROPERTIES
    IMPORTED_LOCATION "${SuiteSparseCholmod_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparseCholmod_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SuiteSparseCholmod_CONFIG_LIBRARY}")
endif()
