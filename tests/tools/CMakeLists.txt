# Command-line tests: the real binary run through popen.
cubeswarm_test(test_cli_env
  SOURCES test_cli_env.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_env PRIVATE CUBESWARM_BINARY="$<TARGET_FILE:cubeswarm>")
add_dependencies(test_cli_env cubeswarm)

cubeswarm_test(test_cli_ppo
  SOURCES test_cli_ppo.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_ppo PRIVATE CUBESWARM_BINARY="$<TARGET_FILE:cubeswarm>")
add_dependencies(test_cli_ppo cubeswarm)
