# Debian 12's SuiteSparse 5.12 ships neither CMake config nor pkg-config files.
# Defines SuiteSparse::CHOLMOD (headers in /usr/include/suitesparse; libcholmod pulls its own
# dependencies: AMD, COLAMD, CAMD, CCOLAMD, BLAS, LAPACK).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparse REQUIRED_VARS CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY)
if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::CHOLMOD)
  add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
    IMPORTED_LOCATION ${CHOLMOD_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR})
endif()
