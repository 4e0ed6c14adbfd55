cubeswarm_test(test_graph
  SOURCES test_ensemble.cpp test_connectivity.cpp test_stencil.cpp test_lattice.cpp test_straight_runs.cpp
  LIBS cubeswarm_graph Boost::boost)
