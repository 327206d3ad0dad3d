# Allocation-free algorithms, templated on the scalar. Depends on Eigen only.
add_library(wiper_algo STATIC
  src/status.cpp)
target_include_directories(wiper_algo PUBLIC include)
target_link_libraries(wiper_algo PUBLIC wiper_eigen PRIVATE wiper_warnings)
