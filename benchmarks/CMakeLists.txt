find_package(benchmark 1.7 CONFIG)
if(NOT benchmark_FOUND)
  message(STATUS "loft: Google Benchmark not found; benchmarks are not built")
  return()
endif()

# loft_add_benchmark(<name> <sources...> [LIBS <targets...>])
# Run with: <name> --benchmark_out=<name>.json --benchmark_out_format=json (scripts/bench.sh).
function(loft_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE loft::loft loft_dev_flags benchmark::benchmark ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    LOFT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    LOFT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endfunction()

file(GLOB _dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _dirs)
foreach(_d IN LISTS _dirs)
  if(IS_DIRECTORY "${_d}" AND EXISTS "${_d}/CMakeLists.txt")
    add_subdirectory("${_d}")
  endif()
endforeach()
