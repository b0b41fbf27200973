# Precompiled headers. Most of a cold build's time went to parsing the same third-party
# headers in every translation unit (Eigen, ceres/jet.h, nlohmann/json, GoogleTest, the
# standard library). A group of targets compiled with the same flags shares one precompiled
# header: the first target builds it, the others reuse it. It changes which declarations a
# file sees before its own includes, never the code the compiler generates from it.
option(STEERCAL_PRECOMPILED_HEADERS "Precompile the third-party headers" ON)

set(STEERCAL_PCH_HEADERS
  <algorithm> <array> <cmath> <cstdio> <filesystem> <fstream> <functional> <map> <memory>
  <optional> <sstream> <stdexcept> <string> <string_view> <vector>
  <Eigen/Core> <Eigen/Geometry> <Eigen/LU> <Eigen/Cholesky> <ceres/jet.h>
  <nlohmann/json.hpp>)

# steercal_share_precompiled_headers(DONOR [REUSERS...] [EXTRA header...]): DONOR compiles
# the common headers plus EXTRA; every REUSER must have DONOR's compile flags and definitions.
function(steercal_share_precompiled_headers donor)
  if(NOT STEERCAL_PRECOMPILED_HEADERS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "EXTRA" ${ARGN})
  target_precompile_headers(${donor} PRIVATE ${STEERCAL_PCH_HEADERS} ${ARG_EXTRA})
  foreach(target IN LISTS ARG_UNPARSED_ARGUMENTS)
    set_target_properties(${target} PROPERTIES PRECOMPILE_HEADERS_REUSE_FROM ${donor})
  endforeach()
  if(CCACHE_PROGRAM)
    foreach(target IN ITEMS ${donor} ${ARG_UNPARSED_ARGUMENTS})
      target_compile_options(${target} PRIVATE -fpch-preprocess)
    endforeach()
  endif()
endfunction()
