# Consumer tests: a ten-line project builds and runs against (1) a staging install of loft and
# (2) loft pulled in with add_subdirectory.
if(NOT LOFT_CONSUMER_TESTS)
  return()
endif()
set(_stage "${CMAKE_CURRENT_BINARY_DIR}/stage")
if(TARGET loft::openmesh)
  set(_expect_openmesh ON)
else()
  set(_expect_openmesh OFF)
endif()
set(_common -DLOFT_CXX=${CMAKE_CXX_COMPILER} -DLOFT_GENERATOR=${CMAKE_GENERATOR}
  -DLOFT_EXPECT_OPENMESH=${_expect_openmesh})
add_test(NAME consumer.install
  COMMAND ${CMAKE_COMMAND} ${_common}
    -DMODE=install -DLOFT_BINARY_DIR=${PROJECT_BINARY_DIR} -DSTAGE=${_stage}
    -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/project -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
add_test(NAME consumer.add_subdirectory
  COMMAND ${CMAKE_COMMAND} ${_common}
    -DMODE=subdir -DLOFT_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/subdir -DWORK=${CMAKE_CURRENT_BINARY_DIR}/subdir_work
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer.install consumer.add_subdirectory PROPERTIES TIMEOUT 600)
