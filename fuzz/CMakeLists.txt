# Standalone libFuzzer project for loft's file readers (issue 18). Not part of the main build or
# CI. Configure with clang (libFuzzer ships with it):
#   cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14
#   cmake --build build/fuzz -j2
# or run everything with scripts/fuzz.sh [SECONDS]. See fuzz/README.md.
cmake_minimum_required(VERSION 3.16)
project(loft_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "loft fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

set(LOFT_FUZZ_SANITIZERS "fuzzer,address,undefined"
    CACHE STRING "the -fsanitize= list of the fuzz targets")
set(LOFT_FUZZ_FLAGS -fsanitize=${LOFT_FUZZ_SANITIZERS} -fno-sanitize-recover=all
                    -fno-omit-frame-pointer -g)

# The targets: fuzz_<name> from <name>.cpp.
set(LOFT_FUZZ_TARGETS contour xyz ply obj protocol candidates)
foreach(t IN LISTS LOFT_FUZZ_TARGETS)
  add_executable(fuzz_${t} ${t}.cpp)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../include
                                               ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${t} PRIVATE Eigen3::Eigen Threads::Threads)
  target_compile_options(fuzz_${t} PRIVATE ${LOFT_FUZZ_FLAGS})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=${LOFT_FUZZ_SANITIZERS})
endforeach()

# The tool targets: each tool's main.cpp compiled in under another name (fuzz/tool_harness.hpp),
# run on the fuzzed file with a command line chosen by the first input byte. They need what the
# tools need (CLI11, nlohmann_json; loft-repair is built without CGAL: its default native
# triangulator).
find_package(CLI11 QUIET CONFIG)
find_package(nlohmann_json QUIET CONFIG)
set(LOFT_FUZZ_TOOL_TARGETS)
if(CLI11_FOUND AND nlohmann_json_FOUND)
  list(APPEND LOFT_FUZZ_TOOL_TARGETS tool_vipss tool_sections tool_repair)
else()
  message(STATUS "tool fuzz targets: skipped (need CLI11 and nlohmann_json)")
endif()
foreach(t IN LISTS LOFT_FUZZ_TOOL_TARGETS)
  add_executable(fuzz_${t} ${t}.cpp)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../include
                                               ${CMAKE_CURRENT_SOURCE_DIR}/../tools
                                               ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${t} PRIVATE Eigen3::Eigen Threads::Threads CLI11::CLI11
                                          nlohmann_json::nlohmann_json)
  target_compile_options(fuzz_${t} PRIVATE ${LOFT_FUZZ_FLAGS})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=${LOFT_FUZZ_SANITIZERS})
endforeach()
