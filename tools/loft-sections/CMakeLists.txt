# loft-sections: reconstruction from cross-sections (dissertation 2.4), part 1: input checks,
# consistency report, plane arrangement and the conforming tet mesh (--until mesh).
# Needs CLI11 and nlohmann_json; MIT unless built with loft::tetgen (--mesher tetgen, AGPL).
find_package(CLI11 QUIET CONFIG)
find_package(nlohmann_json QUIET CONFIG)
if(NOT CLI11_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "loft-sections: skipped (needs CLI11 and nlohmann_json)")
  return()
endif()
add_executable(loft-sections main.cpp)
# tools/common/tool_support.hpp: progress drawn only on a terminal (--quiet: none)
target_include_directories(loft-sections PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(loft-sections PRIVATE loft::loft loft_dev_flags CLI11::CLI11
                                            nlohmann_json::nlohmann_json)
if(TARGET loft::tetgen)  # --mesher tetgen; the binary is then bound by TetGen's AGPL
  target_link_libraries(loft-sections PRIVATE loft::tetgen)
endif()

if(LOFT_BUILD_TESTS)
  # Exit codes, one-line errors, output files and STATS.json fields on small networks.
  add_executable(loft-sections-tool-test tool_test.cpp)
  # tools/common/tool_test_support.hpp: the pseudo-terminal and capture helpers of tool tests
  target_include_directories(loft-sections-tool-test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
  target_link_libraries(loft-sections-tool-test PRIVATE loft::loft loft_dev_flags
                                                        nlohmann_json::nlohmann_json)
  if(TARGET loft::tetgen)  # the tool has --mesher tetgen
    target_compile_definitions(loft-sections-tool-test PRIVATE LOFT_SECTIONS_WITH_TETGEN=1)
    if(LOFT_SHARED_DIR)  # liver's crossing-point fallback (skipped when the data is absent)
      target_compile_definitions(loft-sections-tool-test
                                 PRIVATE LOFT_SECTIONS_SHARED_DIR="${LOFT_SHARED_DIR}")
    endif()
  endif()
  add_test(NAME tools.loft_sections
           COMMAND loft-sections-tool-test $<TARGET_FILE:loft-sections>
                   ${CMAKE_CURRENT_BINARY_DIR}/tool_test)
  set_tests_properties(tools.loft_sections PROPERTIES TIMEOUT 600)
endif()

if(LOFT_BUILD_TESTS)
  # Part 3: --until selection (constraints, protocol files, pins, exit 4 with STATS).
  add_executable(loft-sections-selection-test selection_tool_test.cpp)
  target_include_directories(loft-sections-selection-test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
  target_link_libraries(loft-sections-selection-test PRIVATE loft::loft loft_dev_flags
                                                             nlohmann_json::nlohmann_json)
  add_test(NAME tools.loft_sections_selection
           COMMAND loft-sections-selection-test $<TARGET_FILE:loft-sections>
                   ${CMAKE_CURRENT_BINARY_DIR}/selection_test)
  set_tests_properties(tools.loft_sections_selection PROPERTIES TIMEOUT 300)
endif()

if(LOFT_BUILD_TESTS)
  # The inputs fuzz_tool_sections found (tests/fuzz_regressions/tool_sections/), replayed with
  # the command line that found them: exit 0-4, failures as one prefixed line, no memory error
  # in the sanitizer build.
  add_test(NAME tools.loft_sections_fuzz_regressions
    COMMAND ${CMAKE_COMMAND}
      -DTOOL=$<TARGET_FILE:loft-sections>
      -DDIR=${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/tool_sections
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz_regressions
      -DPREFIX=loft-sections -DCODES=0,1,2,3,4 -DARGS=--threads,1,--resolution,3
      -P ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/replay_tool.cmake)
  set_tests_properties(tools.loft_sections_fuzz_regressions PROPERTIES TIMEOUT 300)
endif()
