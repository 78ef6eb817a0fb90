# loft_add_example(<name> <sources...> [LIBS <targets...>])
function(loft_add_example name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  loft_dev_executable(${name} SOURCES ${ARG_UNPARSED_ARGUMENTS} LIBS ${ARG_LIBS})
endfunction()

loft_add_example(loft-core-demo core_demo.cpp)

# Each module has <dir>/<module>/CMakeLists.txt; adding one needs no edit here.
loft_add_subdirectories()
