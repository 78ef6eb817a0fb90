# The C++ examples of README.md ("Two first programs"), extracted at configure time and built
# like the other examples, so that the README's code keeps compiling: the n-th ```cpp block
# becomes readme_example_<n>.cpp in the build folder and the executable loft-readme-example-<n>.
set(_readme "${PROJECT_SOURCE_DIR}/README.md")
if(NOT EXISTS "${_readme}")
  return()
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_readme}")
file(READ "${_readme}" _text)
# CMake lists split on ';' and treat brackets specially: protect them while splitting
string(REPLACE ";" "@LOFT_SEMICOLON@" _text "${_text}")
string(REPLACE "[" "@LOFT_LBRACKET@" _text "${_text}")
string(REPLACE "]" "@LOFT_RBRACKET@" _text "${_text}")
string(REGEX MATCHALL "```cpp\n[^`]*```" _blocks "${_text}")
set(_n 0)
foreach(_block IN LISTS _blocks)
  math(EXPR _n "${_n} + 1")
  string(REGEX REPLACE "^```cpp\n" "" _code "${_block}")
  string(REGEX REPLACE "```$" "" _code "${_code}")
  string(REPLACE "@LOFT_SEMICOLON@" ";" _code "${_code}")
  string(REPLACE "@LOFT_LBRACKET@" "[" _code "${_code}")
  string(REPLACE "@LOFT_RBRACKET@" "]" _code "${_code}")
  set(_src "${CMAKE_CURRENT_BINARY_DIR}/readme_example_${_n}.cpp")
  file(WRITE "${_src}.new" "// extracted from README.md (examples/readme/CMakeLists.txt)\n${_code}")
  configure_file("${_src}.new" "${_src}" COPYONLY)  # touched only when it changed
  # LIBS: the first example reconstructs with Vipss<3>, compiled once in loft_vipss_instances
  loft_add_example(loft-readme-example-${_n} "${_src}" LIBS loft_vipss_instances)
endforeach()
if(_n LESS 2)
  message(FATAL_ERROR "examples/readme: expected the two C++ examples of README.md, found ${_n}")
endif()
