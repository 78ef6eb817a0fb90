# loft-repair: repairs an inconsistent .contour curve network (dissertation ch. 3).
# Needs CLI11 and nlohmann_json. The plane triangulations use loft::NativeTriangulator (MIT);
# with CGAL (loft::cgal, GPL-3) `--triangulator cgal` selects the CGAL adapter as a cross-check.
find_package(CLI11 QUIET CONFIG)
find_package(nlohmann_json QUIET CONFIG)
if(NOT CLI11_FOUND OR NOT nlohmann_json_FOUND)
  message(STATUS "loft-repair: skipped (needs CLI11 and nlohmann_json)")
  return()
endif()
add_executable(loft-repair main.cpp)
# tools/common/tool_support.hpp: the command-line conventions shared by every tool.
target_include_directories(loft-repair PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(loft-repair PRIVATE loft::loft loft_dev_flags CLI11::CLI11
                                          nlohmann_json::nlohmann_json)
if(TARGET loft::cgal)
  target_link_libraries(loft-repair PRIVATE loft::cgal)
  target_compile_definitions(loft-repair PRIVATE LOFT_REPAIR_WITH_CGAL)
endif()

if(LOFT_BUILD_TESTS)
  # Exit codes, one-line errors and STATS.json fields on a synthetic network (tool_test.cpp).
  add_executable(loft-repair-tool-test tool_test.cpp)
  target_include_directories(loft-repair-tool-test PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
  target_link_libraries(loft-repair-tool-test PRIVATE loft::loft loft_dev_flags
                                                      nlohmann_json::nlohmann_json)
  add_test(NAME tools.loft_repair
           COMMAND loft-repair-tool-test $<TARGET_FILE:loft-repair>
                   ${CMAKE_CURRENT_BINARY_DIR}/tool_test)
  set_tests_properties(tools.loft_repair PROPERTIES TIMEOUT 600)
  # Every shipped network in LOFT_SHARED_DIR with only INPUT and -o: consistent, exact on the lines, within
  # 10x of the published-parameter run (issue 14). Label `slow` (~1 min under the sanitizers):
  # the sanitizer run leaves it out (`ctest -LE slow`); warns and passes when the data are absent.
  add_test(NAME tools.loft_repair_shipped
           COMMAND loft-repair-tool-test $<TARGET_FILE:loft-repair>
                   ${CMAKE_CURRENT_BINARY_DIR}/tool_test_shipped ${LOFT_SHARED_DIR})
  set_tests_properties(tools.loft_repair_shipped PROPERTIES TIMEOUT 600 LABELS slow)
  # The inputs fuzz_tool_repair found (tests/fuzz_regressions/tool_repair/), replayed with the
  # target's base command line (fuzz/tool_repair.cpp, with --stats): exit 0-3, failures as one
  # prefixed line, no memory error in the sanitizer build.
  add_test(NAME tools.loft_repair_fuzz_regressions
    COMMAND ${CMAKE_COMMAND}
      -DTOOL=$<TARGET_FILE:loft-repair>
      -DDIR=${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/tool_repair
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz_regressions
      -DPREFIX=loft-repair -DCODES=0,1,2,3 -DOUT_EXT=.contour
      "-DARGS=--quiet,--threads,1,--step-fraction,0.1,--area-fraction,0.01,--max-iter,20,--max-vertices,1000,--stats,${CMAKE_CURRENT_BINARY_DIR}/fuzz_regressions/s.json"
      -P ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/replay_tool.cmake)
  set_tests_properties(tools.loft_repair_fuzz_regressions PROPERTIES TIMEOUT 300)
  # The same inputs without the size limit: the whole run, site analysis included (label `slow`:
  # the release build only; tool_repair/small_feature_4780_vertices.contour takes 3 s there).
  add_test(NAME tools.loft_repair_fuzz_regressions_unlimited
    COMMAND ${CMAKE_COMMAND}
      -DTOOL=$<TARGET_FILE:loft-repair>
      -DDIR=${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/tool_repair
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz_regressions_unlimited
      -DPREFIX=loft-repair -DCODES=0,1,2,3 -DOUT_EXT=.contour
      "-DARGS=--quiet,--threads,1,--step-fraction,0.1,--area-fraction,0.01,--max-iter,20,--stats,${CMAKE_CURRENT_BINARY_DIR}/fuzz_regressions_unlimited/s.json"
      -P ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/replay_tool.cmake)
  set_tests_properties(tools.loft_repair_fuzz_regressions_unlimited
                       PROPERTIES TIMEOUT 300 LABELS slow)
endif()
