# Command-line tools; each lives in tools/<name>/ with its own CMakeLists.txt.
file(GLOB _dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _dirs)
foreach(_d IN LISTS _dirs)
  if(IS_DIRECTORY "${_d}" AND EXISTS "${_d}/CMakeLists.txt")
    add_subdirectory("${_d}")
  endif()
endforeach()
