add_library(cubeswarm_graph
  ensemble.cpp
  connectivity.cpp
  stencil.cpp
  lattice.cpp
  file_io.cpp
  allocator.cpp
)
target_include_directories(cubeswarm_graph PUBLIC ${CMAKE_SOURCE_DIR}/lib)
