# scripts/plot_figures.py (the line charts, matplotlib) on small synthetic results tables, run by the
# Python that `cubeswarm figures` runs it with.
add_test(NAME plot_figures COMMAND ${CUBESWARM_PYTHON} -m unittest test_plot_figures
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(plot_figures PROPERTIES LABELS plot ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
add_test(NAME plot_zero_shot COMMAND ${CUBESWARM_PYTHON} -m unittest test_plot_zero_shot
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(plot_zero_shot PROPERTIES LABELS plot ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
