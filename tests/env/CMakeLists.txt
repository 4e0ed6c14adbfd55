cubeswarm_test(test_env
  SOURCES test_moves.cpp test_overlap.cpp test_target.cpp test_initial.cpp test_environment.cpp test_vec_env.cpp test_start_distribution.cpp
          test_solver.cpp test_assignment.cpp test_lower_bound.cpp test_planner.cpp test_svg.cpp test_render.cpp
  LIBS cubeswarm_env)
