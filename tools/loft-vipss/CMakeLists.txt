# loft-vipss: the VIPSS command-line tool (issue 4). Needs loft/vipss.hpp (task "vipss").
if(NOT EXISTS "${PROJECT_SOURCE_DIR}/include/loft/vipss.hpp")
  message(STATUS "loft-vipss: include/loft/vipss.hpp not found; the tool is not built")
  return()
endif()
find_package(CLI11 QUIET CONFIG)
find_package(nlohmann_json QUIET CONFIG)
if(NOT CLI11_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "loft-vipss: skipped (needs CLI11 and nlohmann_json)")
  return()
endif()
add_executable(loft-vipss main.cpp)
# tools/common/tool_support.hpp: the command-line conventions shared by every tool.
target_include_directories(loft-vipss PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(loft-vipss PRIVATE loft::loft loft_dev_flags loft_vipss_instances
                                         CLI11::CLI11 nlohmann_json::nlohmann_json)
if(LOFT_INSTALL)
  install(TARGETS loft-vipss RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()

if(LOFT_BUILD_TESTS AND EXISTS "${PROJECT_SOURCE_DIR}/data/points/torus_n50.xyz")
  # Exit codes and outputs of the tool on tiny inputs (tools/loft-vipss/tool_test.cmake).
  add_test(NAME tools.loft_vipss
    COMMAND ${CMAKE_COMMAND}
      -DTOOL=$<TARGET_FILE:loft-vipss>
      -DDATA=${PROJECT_SOURCE_DIR}/data/points
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/tool_test
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tool_test.cmake)
  set_tests_properties(tools.loft_vipss PROPERTIES TIMEOUT 300)
  # The shipped anchor point sets give closed manifold meshes of the sampled genus.
  add_test(NAME tools.loft_vipss_anchors
    COMMAND ${CMAKE_COMMAND}
      -DTOOL=$<TARGET_FILE:loft-vipss>
      -DDATA=${PROJECT_SOURCE_DIR}/data/points
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/anchors_test
      -P ${CMAKE_CURRENT_SOURCE_DIR}/anchors_test.cmake)
  set_tests_properties(tools.loft_vipss_anchors PROPERTIES TIMEOUT 600)
endif()
