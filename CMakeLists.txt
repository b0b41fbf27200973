cmake_minimum_required(VERSION 3.25)
project(steercal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/precompiled_headers.cmake)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  if(STEERCAL_PRECOMPILED_HEADERS)
    # ccache caches files compiled with a precompiled header only with these settings and
    # -fpch-preprocess (ccache's manual, "Precompiled headers"; the flag is added to the
    # targets that use one, cmake/precompiled_headers.cmake).
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
        CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
        ${CCACHE_PROGRAM})
  endif()
endif()

# Unity builds: each target's sources are compiled in batches of 8 (one translation unit
# per batch), so the third-party headers (Eigen, Ceres, CLI11, nlohmann/json, fmt) are
# parsed once per batch rather than once per file; a cold build takes about half as long
# (docs/performance.md, "Build time"). Files that must stay alone say so with
# SKIP_UNITY_BUILD_INCLUSION. Turn it off to compile file by file (say, to check that each
# file includes what it uses).
option(STEERCAL_UNITY_BUILD "Compile each target's sources in batches" ON)
set(CMAKE_UNITY_BUILD ${STEERCAL_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

option(STEERCAL_WERROR "Treat warnings as errors" OFF)
option(STEERCAL_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(STEERCAL_BUILD_TESTS "Build the test suite" ON)

# Warnings for our own targets only; third-party headers are included as SYSTEM.
add_library(steercal_warnings INTERFACE)
target_compile_options(steercal_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                   -Wconversion -Wno-sign-conversion)
# GCC 12 reports a false -Wrestrict inside std::string's operator+ at -O2 and above
# (GCC bug 105651); it is not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(steercal_warnings INTERFACE -Wno-restrict)
endif()
if(STEERCAL_WERROR)
  target_compile_options(steercal_warnings INTERFACE -Werror)
endif()
if(STEERCAL_SANITIZE)
  # -fno-sanitize-recover: an undefined-behaviour report ends the process, so its test fails
  # (UBSan would print and carry on, and ctest shows a passing test's output only in its log).
  # -O1, as ASan's manual advises for a usable speed: at -O0 every Eigen operation on a
  # 3-vector is a call, and the suite took well over an hour. Without UBSan's alignment
  # check, which doubles the compile time at -O1: Eigen's own assertions (no NDEBUG here)
  # check its aligned members, and the full set ran clean (docs/reliability.md, "Sanitizers").
  target_compile_options(steercal_warnings INTERFACE -fsanitize=address,undefined
                         -fno-sanitize=alignment -fno-sanitize-recover=all
                         -fno-omit-frame-pointer -O1)
  target_link_options(steercal_warnings INTERFACE -fsanitize=address,undefined)
endif()

# libFuzzer harnesses of the input readers (fuzz/, docs/reliability.md#fuzzing). Every
# library is instrumented for coverage and the sanitizers, so the flags are set here, before
# the libraries; fuzz/CMakeLists.txt adds the harnesses.
option(STEERCAL_FUZZ "Build the readers' libFuzzer harnesses (Clang) instead of the program" OFF)
if(STEERCAL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STEERCAL_FUZZ needs Clang's libFuzzer, but the compiler is "
                        "${CMAKE_CXX_COMPILER_ID}; configure with CC=clang CXX=clang++ "
                        "(scripts/fuzz.sh does)")
  endif()
  # No recovery: a UBSan report must stop the run, or libFuzzer would not see it. Without
  # NDEBUG, Eigen's index checks are on too.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -UNDEBUG)
  add_link_options(-fsanitize=address,undefined)
endif()

option(STEERCAL_AVX2 "Compile for x86-64-v3 (AVX2, FMA) when the building machine has it" ON)

# The numeric core is small dense linear algebra on 3- and 6-vectors, and AVX2/FMA are worth
# several percent on a right-hand side (docs/performance.md). x86-64-v3 rather than
# -march=native: the same code on every machine that has it, and no AVX-512 (GCC 12 warns
# falsely inside its AVX-512 intrinsics, bug 105593). Every target gets the same flags, so
# the Eigen types our libraries pass each other have one layout; no Eigen type crosses the
# interfaces of the Debian libraries we link (Ceres takes double arrays). Turn it off for a
# binary that must run on an older machine.
if(STEERCAL_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -march=x86-64-v3)
  check_cxx_source_runs([[
    int main() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? 0 : 1; }
  ]] STEERCAL_HOST_HAS_AVX2)
  unset(CMAKE_REQUIRED_FLAGS)
  if(STEERCAL_HOST_HAS_AVX2)
    # No contraction into FMAs: a·b + c keeps its two roundings, so results (the sweep
    # axes' exact mirror symmetry, say) are those of the baseline x86-64 build.
    add_compile_options(-march=x86-64-v3 -ffp-contract=off)
    # GCC 12 reports Eigen's 256-bit packet paths for 3-vectors, which the size checks never
    # take, as out of bounds (a false positive of its -Warray-bounds with Eigen 3.4).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(steercal_warnings INTERFACE -Wno-array-bounds)
    endif()
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

configure_file(common/include/steercal/common/version.hpp.in
               ${CMAKE_BINARY_DIR}/generated/steercal/common/version.hpp @ONLY)

# Every library is also linked into the installed shared library (realtime/CMakeLists.txt).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_subdirectory(common)
add_subdirectory(kinematics)
add_subdirectory(fit)
add_subdirectory(dynamics)
# The fuzz build needs only the readers' libraries (the maneuver reader is steercal_vehicle's).
if(STEERCAL_FUZZ)
  add_subdirectory(fuzz)
else()
  add_subdirectory(calibration)
  add_subdirectory(realtime)
  add_subdirectory(apps)
  add_subdirectory(bench)
  if(STEERCAL_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
  endif()
endif()
