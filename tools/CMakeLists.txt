# Command-line tools; each lives in tools/<name>/ with its own CMakeLists.txt.
# Each module has <dir>/<module>/CMakeLists.txt; adding one needs no edit here.
loft_add_subdirectories(FIRST loft-repair loft-vipss)
