# Helpers for loft's own tests, examples, benchmarks and tools (not installed).

# loft_dev_executable(<name> SOURCES <files...> [LIBS <targets...>] [DATA_DIRS])
# An executable linked to loft::loft with loft's warning flags; DATA_DIRS defines
# LOFT_TEST_DATA_DIR (the shipped data/) and LOFT_SHARED_DIR (the cache variable below).
set(LOFT_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder of the shared reference data the data tests read when present (tests skip without it)")
function(loft_dev_executable name)
  cmake_parse_arguments(ARG "DATA_DIRS" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE loft::loft loft_dev_flags ${ARG_LIBS})
  if(ARG_DATA_DIRS)
    target_compile_definitions(${name} PRIVATE
      LOFT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
      LOFT_SHARED_DIR="${LOFT_SHARED_DIR}")
  endif()
endfunction()

# loft_add_subdirectories([FIRST <names...>]): add_subdirectory() for every direct subfolder of the
# current source folder that has a CMakeLists.txt, the FIRST ones first, then the others in sorted
# order (adding a module needs no edit of the parent). Make starts the targets of earlier folders
# first: folders with the most expensive translation units go FIRST, so that on two cores the
# longest compiles do not start last with the other core idle (docs/development.md).
function(loft_add_subdirectories)
  cmake_parse_arguments(ARG "" "" "FIRST" ${ARGN})
  file(GLOB _all LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
  list(SORT _all)
  set(_dirs "")
  foreach(_f IN LISTS ARG_FIRST)
    list(APPEND _dirs "${CMAKE_CURRENT_SOURCE_DIR}/${_f}")
  endforeach()
  foreach(_d IN LISTS _all)
    if(NOT _d IN_LIST _dirs)
      list(APPEND _dirs "${_d}")
    endif()
  endforeach()
  foreach(_d IN LISTS _dirs)
    if(IS_DIRECTORY "${_d}" AND EXISTS "${_d}/CMakeLists.txt")
      add_subdirectory("${_d}")
    endif()
  endforeach()
endfunction()

# Shared explicit instantiations (cmake/instances/): the heavy templates that several of loft's
# own executables use with the same arguments, compiled once per build. A target that links
# loft_<name>_instances gets the matching LOFT_<NAME>_EXTERN_TEMPLATES definition, which makes the
# header declare those instantiations `extern`. Off (-DLOFT_SHARED_INSTANCES=OFF): every
# executable compiles its own, as a user's program does.
option(LOFT_SHARED_INSTANCES "Compile the heavy default instantiations once for loft's own executables" ON)
function(loft_dev_instances name)
  string(TOUPPER "${name}" _N)
  if(LOFT_SHARED_INSTANCES)
    add_library(loft_${name}_instances STATIC "${PROJECT_SOURCE_DIR}/cmake/instances/${name}.cpp")
    target_link_libraries(loft_${name}_instances PUBLIC loft::loft loft_dev_flags)
    target_compile_definitions(loft_${name}_instances INTERFACE LOFT_${_N}_EXTERN_TEMPLATES=1)
  else()
    add_library(loft_${name}_instances INTERFACE)
  endif()
endfunction()
