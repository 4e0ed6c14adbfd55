# Command-line tests: the real binary run as a user runs it (tests/support/cli_runner.hpp, child_process.hpp).
foreach(name test_cli_env test_cli_gnn test_cli_ppo test_cli_sweep test_cli_crash)
  cubeswarm_test(${name}
    SOURCES ${name}.cpp
    LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE CUBESWARM_BINARY="$<TARGET_FILE:cubeswarm>")
  add_dependencies(${name} cubeswarm)
endforeach()
target_compile_definitions(test_cli_ppo PRIVATE CUBE_CONTROLLER_BINARY="$<TARGET_FILE:cube_controller>")
target_compile_definitions(test_cli_sweep PRIVATE CUBESWARM_PYTHON="${CUBESWARM_PYTHON}")
add_dependencies(test_cli_ppo cube_controller)

# A real Slurm on this machine (scripts/slurm_local); skipped where slurm-wlm and munge are missing.
cubeswarm_test(test_cli_slurm
  SOURCES test_cli_slurm.cpp
  LIBS nlohmann_json::nlohmann_json
  LABEL slurm)
target_compile_definitions(test_cli_slurm PRIVATE CUBESWARM_BINARY="$<TARGET_FILE:cubeswarm>"
                                                  CUBESWARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_cli_slurm cubeswarm)

if(CUBESWARM_SANITIZE OR CUBESWARM_FUZZ)
  target_compile_definitions(test_cli_ppo PRIVATE CUBESWARM_SANITIZED)
endif()
