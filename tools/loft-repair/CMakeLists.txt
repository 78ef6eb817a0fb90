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
  # prefixed line, no memory error in the sanitizer build. `_unlimited`: the same without
  # --max-vertices, the whole run with its site analysis (label `slow`: the release build only;
  # tool_repair/small_feature_4780_vertices.contour takes 3 s there).
  foreach(_name IN ITEMS fuzz_regressions fuzz_regressions_unlimited)
    set(_work ${CMAKE_CURRENT_BINARY_DIR}/${_name})
    set(_args --quiet,--threads,1,--step-fraction,0.1,--area-fraction,0.01,--max-iter,20)
    if(_name STREQUAL "fuzz_regressions")
      string(APPEND _args ,--max-vertices,1000)
    endif()
    add_test(NAME tools.loft_repair_${_name}
      COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:loft-repair>
        -DDIR=${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/tool_repair -DWORK=${_work}
        -DPREFIX=loft-repair -DCODES=0,1,2,3 -DOUT_EXT=.contour "-DARGS=${_args},--stats,${_work}/s.json"
        -P ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/replay_tool.cmake)
    set_tests_properties(tools.loft_repair_${_name} PROPERTIES TIMEOUT 300)
  endforeach()
  set_tests_properties(tools.loft_repair_fuzz_regressions_unlimited PROPERTIES LABELS slow)
endif()
