cmake_minimum_required(VERSION 3.16)

# The version lives in one place: include/loft/core/version.hpp.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/include/loft/core/version.hpp" _loft_version_hpp)
foreach(_part MAJOR MINOR PATCH)
  string(REGEX MATCH "#define LOFT_VERSION_${_part} ([0-9]+)" _m "${_loft_version_hpp}")
  set(_loft_${_part} "${CMAKE_MATCH_1}")
endforeach()

project(loft
  VERSION ${_loft_MAJOR}.${_loft_MINOR}.${_loft_PATCH}
  DESCRIPTION "Surface reconstruction from spatial curves and points (header-only C++17)"
  HOMEPAGE_URL "https://example.invalid/loft"
  LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(LOFT_IS_TOP_LEVEL ON)
else()
  set(LOFT_IS_TOP_LEVEL OFF)
endif()

option(LOFT_BUILD_TESTS "Build loft's tests" ${LOFT_IS_TOP_LEVEL})
option(LOFT_BUILD_EXAMPLES "Build loft's examples" ${LOFT_IS_TOP_LEVEL})
option(LOFT_BUILD_BENCHMARKS "Build loft's benchmarks" ${LOFT_IS_TOP_LEVEL})
option(LOFT_BUILD_TOOLS "Build loft's command-line tools" ${LOFT_IS_TOP_LEVEL})
option(LOFT_INSTALL "Generate loft's install rules" ${LOFT_IS_TOP_LEVEL})
option(LOFT_WITH_OPENMP "Link OpenMP into loft::loft (Eigen's parallel products)" ON)
option(LOFT_NATIVE "Compile loft's own tests, examples, tools and benchmarks with -march=native" ${LOFT_IS_TOP_LEVEL})
option(LOFT_WERROR "Treat warnings as errors in loft's own targets" ${LOFT_IS_TOP_LEVEL})
option(LOFT_SANITIZE "Build loft's own targets with AddressSanitizer + UBSan" OFF)
option(LOFT_HEADER_CHECK "Compile every public header on its own" ${LOFT_IS_TOP_LEVEL})
option(LOFT_CONSUMER_TESTS "Test an installed loft and add_subdirectory from a consumer project" ${LOFT_IS_TOP_LEVEL})

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(LOFT_IS_TOP_LEVEL)
  find_program(LOFT_CCACHE ccache)
  if(LOFT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${LOFT_CCACHE}")
  endif()
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# ---------------------------------------------------------------- the library
add_library(loft INTERFACE)
add_library(loft::loft ALIAS loft)
target_include_directories(loft INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(loft INTERFACE cxx_std_17)
target_link_libraries(loft INTERFACE Eigen3::Eigen Threads::Threads)
set(LOFT_HAVE_OPENMP OFF)
if(LOFT_WITH_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(loft INTERFACE OpenMP::OpenMP_CXX)
    set(LOFT_HAVE_OPENMP ON)
  endif()
endif()

# Optional adapters: loft::<name> exists only when its package is found.
include(LoftAdapters)
include(LoftDev)

# Flags for loft's own targets only (never in the INTERFACE of loft::loft).
add_library(loft_dev_flags INTERFACE)
target_compile_options(loft_dev_flags INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports false -Wmaybe-uninitialized inside Eigen's vectorised kernels (products,
# reductions; AVX-512 with -march=native). Off for loft's own targets only, never for consumers.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(loft_dev_flags INTERFACE -Wno-maybe-uninitialized)
endif()
if(LOFT_WERROR)
  target_compile_options(loft_dev_flags INTERFACE -Werror)
endif()
if(LOFT_NATIVE)
  target_compile_options(loft_dev_flags INTERFACE -march=native)
endif()
if(LOFT_SANITIZE)
  target_compile_options(loft_dev_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(loft_dev_flags INTERFACE -fsanitize=address,undefined)
endif()

if(LOFT_BUILD_TESTS OR LOFT_BUILD_EXAMPLES OR LOFT_BUILD_TOOLS OR LOFT_BUILD_BENCHMARKS)
  loft_dev_instances(vipss)
endif()

# ---------------------------------------------------------------- install
if(LOFT_INSTALL)
  set(LOFT_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/loft")
  install(DIRECTORY include/ DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" FILES_MATCHING PATTERN "*.hpp")
  install(TARGETS loft EXPORT loft-targets)
  install(EXPORT loft-targets NAMESPACE loft:: DESTINATION "${LOFT_CMAKE_DIR}")
  foreach(_a IN LISTS LOFT_ADAPTERS_FOUND)
    install(TARGETS loft_${_a} EXPORT loft-${_a}-targets)
    install(EXPORT loft-${_a}-targets NAMESPACE loft:: DESTINATION "${LOFT_CMAKE_DIR}")
  endforeach()
  configure_package_config_file(cmake/loft-config.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/loft-config.cmake" INSTALL_DESTINATION "${LOFT_CMAKE_DIR}")
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/loft-config-version.cmake"
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/loft-config.cmake"
    "${CMAKE_CURRENT_BINARY_DIR}/loft-config-version.cmake"
    cmake/FindLBFGSpp.cmake cmake/FindTetGen.cmake cmake/LoftAdapterDeps.cmake
    DESTINATION "${LOFT_CMAKE_DIR}")
endif()

# ---------------------------------------------------------------- API reference
# `cmake --build <dir> --target loft_docs` writes the Doxygen HTML to <dir>/doxygen (docs/Doxyfile;
# formulas by the local MathJax of Debian's libjs-mathjax, nothing downloaded).
if(LOFT_IS_TOP_LEVEL)
  find_program(LOFT_DOXYGEN doxygen)
  if(LOFT_DOXYGEN)
    add_custom_target(loft_docs
      COMMAND ${CMAKE_COMMAND} -E env LOFT_DOXYGEN_OUTPUT=${CMAKE_BINARY_DIR}/doxygen
              ${LOFT_DOXYGEN} docs/Doxyfile
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} VERBATIM)
  endif()
endif()

# ---------------------------------------------------------------- own targets
# Tools first, then tests: Make starts the targets in this order, and the tools hold some of the
# most expensive translation units (docs/development.md, "the tail of the build").
if(LOFT_BUILD_TESTS)
  enable_testing()
  # The API reference builds without a warning (docs/Doxyfile turns warnings into errors).
  if(LOFT_IS_TOP_LEVEL AND LOFT_DOXYGEN)
    add_test(NAME docs.doxygen
      COMMAND ${CMAKE_COMMAND} -E env LOFT_DOXYGEN_OUTPUT=${CMAKE_BINARY_DIR}/doxygen-test
              ${LOFT_DOXYGEN} docs/Doxyfile
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(docs.doxygen PROPERTIES TIMEOUT 300)
  endif()
endif()
if(LOFT_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(LOFT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LOFT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LOFT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(LOFT_IS_TOP_LEVEL)
  message(STATUS "loft ${PROJECT_VERSION}: adapters found: ${LOFT_ADAPTERS_FOUND}; OpenMP: ${LOFT_HAVE_OPENMP}")
endif()
