# Google Benchmark programs, built into build/bin/ beside cubeswarm.
add_executable(bench_env bench_env.cpp)
target_link_libraries(bench_env PRIVATE cubeswarm_env benchmark::benchmark)
add_executable(bench_gnn bench_gnn.cpp)
target_link_libraries(bench_gnn PRIVATE cubeswarm_gnn benchmark::benchmark)
add_executable(bench_scale bench_scale.cpp)
target_link_libraries(bench_scale PRIVATE cubeswarm_env cubeswarm_gnn)
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE cubeswarm_env)
