find_package(Catch2 2.13 REQUIRED CONFIG)
include(Catch)

# loft_add_test(<name> SOURCES <files...> [LIBS <targets...>])
# One Catch2 executable per module; ctest sees each TEST_CASE through catch_discover_tests.
function(loft_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  loft_dev_executable(${name} SOURCES ${ARG_SOURCES} LIBS Catch2::Catch2WithMain ${ARG_LIBS} DATA_DIRS)
  catch_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES TIMEOUT 600)
endfunction()

# Each module has <dir>/<module>/CMakeLists.txt; adding one needs no edit here.
loft_add_subdirectories()
