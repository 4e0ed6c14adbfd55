cubeswarm_test(test_env
  SOURCES test_moves.cpp test_overlap.cpp test_target.cpp test_initial.cpp test_environment.cpp test_vec_env.cpp test_start_distribution.cpp
          test_solver.cpp test_slide2d.cpp test_pivot3d.cpp test_assignment.cpp test_lower_bound.cpp test_planner.cpp test_svg.cpp test_render.cpp
          test_visited_configurations.cpp
  LIBS cubeswarm_env)
# The shipped target files, compared with the built-in shapes (one file needs the path, not every unit).
set_source_files_properties(test_target.cpp PROPERTIES COMPILE_DEFINITIONS CUBESWARM_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
