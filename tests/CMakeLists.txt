find_package(Catch2 2.13 REQUIRED CONFIG)
include(Catch)

# loft_add_test(<name> SOURCES <files...> [LIBS <targets...>])
# One Catch2 executable per module; ctest sees each TEST_CASE through catch_discover_tests.
function(loft_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE loft::loft loft_dev_flags Catch2::Catch2WithMain ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    LOFT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    LOFT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  catch_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES TIMEOUT 600)
endfunction()

# Each module has tests/<module>/CMakeLists.txt; adding a module needs no edit here.
file(GLOB _loft_test_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _loft_test_dirs)
foreach(_d IN LISTS _loft_test_dirs)
  if(IS_DIRECTORY "${_d}" AND EXISTS "${_d}/CMakeLists.txt")
    add_subdirectory("${_d}")
  endif()
endforeach()
