loft_add_test(test_sections SOURCES input.cpp arrangement.cpp mesh.cpp frontier.cpp candidates.cpp selection.cpp)
