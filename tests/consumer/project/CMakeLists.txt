cmake_minimum_required(VERSION 3.16)
project(loft_consumer LANGUAGES CXX)
find_package(loft 0.1 CONFIG REQUIRED)
find_package(loft CONFIG QUIET COMPONENTS openmesh) # an optional component may be absent
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE loft::loft)
if(loft_openmesh_FOUND)
  target_link_libraries(consumer PRIVATE loft::openmesh)
endif()
