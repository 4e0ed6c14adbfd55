# Command-line tests: the real binary run through popen (tests/support/cli_runner.hpp).
foreach(name test_cli_env test_cli_gnn test_cli_ppo test_cli_sweep)
  cubeswarm_test(${name}
    SOURCES ${name}.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE CUBESWARM_BINARY="$<TARGET_FILE:cubeswarm>")
  add_dependencies(${name} cubeswarm)
endforeach()
target_compile_definitions(test_cli_ppo PRIVATE CUBE_CONTROLLER_BINARY="$<TARGET_FILE:cube_controller>")
add_dependencies(test_cli_ppo cube_controller)
if(CUBESWARM_SANITIZE OR CUBESWARM_FUZZ)
  target_compile_definitions(test_cli_ppo PRIVATE CUBESWARM_SANITIZED)
endif()
