# Every public header compiles on its own with loft's warning flags (-Wall -Wextra -Wpedantic
# -Werror). Adapter headers are checked when their adapter target exists.
if(NOT LOFT_HEADER_CHECK)
  return()
endif()
file(GLOB_RECURSE _hdrs RELATIVE "${PROJECT_SOURCE_DIR}/include" CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/include/loft/*.hpp")
list(SORT _hdrs)
set(_core_srcs "")
set(_adapter_libs "")
foreach(_h IN LISTS _hdrs)
  string(MAKE_C_IDENTIFIER "${_h}" _id)
  set(_src "${CMAKE_CURRENT_BINARY_DIR}/check_${_id}.cpp")
  if(NOT EXISTS "${_src}")
    file(WRITE "${_src}" "#include \"${_h}\"\n#include \"${_h}\"\nint loft_header_check_${_id}();\n")
  endif()
  if(_h MATCHES "^loft/adapters/([a-z0-9]+)")
    set(_a "${CMAKE_MATCH_1}")
    if(TARGET loft::${_a})
      list(APPEND _adapter_srcs_${_a} "${_src}")
      list(APPEND _adapters_used ${_a})
    endif()
  else()
    list(APPEND _core_srcs "${_src}")
  endif()
endforeach()
# -O0: the check is about includes and warnings, and parsing is all its cost; code generation at
# -O3 added 27 % (3.6 s -> 2.6 s per header, docs/development.md). The tests compile every
# header again at the build's own level.
add_library(loft_header_check OBJECT ${_core_srcs})
target_link_libraries(loft_header_check PRIVATE loft::loft loft_dev_flags)
target_compile_options(loft_header_check PRIVATE -O0)
if(_adapters_used)
  list(REMOVE_DUPLICATES _adapters_used)
  foreach(_a IN LISTS _adapters_used)
    add_library(loft_header_check_${_a} OBJECT ${_adapter_srcs_${_a}})
    target_link_libraries(loft_header_check_${_a} PRIVATE loft::${_a} loft_dev_flags)
    target_compile_options(loft_header_check_${_a} PRIVATE -O0)
    add_dependencies(loft_header_check loft_header_check_${_a})
  endforeach()
endif()
# The objects are part of the default build; this test re-checks that the target is up to date
# (it fails if a header stopped compiling on its own since the last build).
add_test(NAME headers.self_contained
  COMMAND ${CMAKE_COMMAND} --build "${PROJECT_BINARY_DIR}" --target loft_header_check)
