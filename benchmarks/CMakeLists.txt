find_package(benchmark 1.7 CONFIG)
if(NOT benchmark_FOUND)
  message(STATUS "loft: Google Benchmark not found; benchmarks are not built")
  return()
endif()

# loft_add_benchmark(<name> <sources...> [LIBS <targets...>])
# Run with: <name> --benchmark_out=<name>.json --benchmark_out_format=json (scripts/bench.sh).
function(loft_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  loft_dev_executable(${name} SOURCES ${ARG_UNPARSED_ARGUMENTS} LIBS benchmark::benchmark ${ARG_LIBS}
                      DATA_DIRS)
endfunction()

# Each module has <dir>/<module>/CMakeLists.txt; adding one needs no edit here.
loft_add_subdirectories()
