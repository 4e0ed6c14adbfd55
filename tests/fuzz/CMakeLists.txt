# Fuzz harnesses (docs/reliability.md "Fuzzing and sanitizers"): one per parser of outside input, each
# source defining LLVMFuzzerTestOneInput. Every build links each harness with replay_main.cpp into
# fuzz_replay_<harness>, which ctest runs over corpus/<harness> and regressions/<harness> (label fuzz,
# seconds); -DCUBESWARM_FUZZ=ON (clang) also builds the libFuzzer binary fuzz_<harness> (scripts/fuzz).
function(cubeswarm_fuzz_harness name)
  cmake_parse_arguments(H "TORCH" "" "LIBS" ${ARGN})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  add_executable(fuzz_replay_${name} ${source} replay_main.cpp)
  set(targets fuzz_replay_${name})
  if(CUBESWARM_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND targets fuzz_${name})
  endif()
  foreach(target ${targets})
    target_link_libraries(${target} PRIVATE ${H_LIBS})
    target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/lib ${CMAKE_SOURCE_DIR}/tests)
    if(H_TORCH)  # LibTorch headers dominate the build time: parse them once, as the libraries do
      target_precompile_headers(${target} REUSE_FROM cubeswarm_gnn)
    endif()
  endforeach()
  add_test(NAME fuzz_replay_${name}
           COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

cubeswarm_fuzz_harness(json_lines LIBS cubeswarm_cli cubeswarm_env)
cubeswarm_fuzz_harness(target_file LIBS cubeswarm_env)
cubeswarm_fuzz_harness(train_config LIBS cubeswarm_ppo)
cubeswarm_fuzz_harness(sweep_grid LIBS cubeswarm_study)
cubeswarm_fuzz_harness(model_dir TORCH LIBS cubeswarm_gnn)
cubeswarm_fuzz_harness(checkpoint TORCH LIBS cubeswarm_ppo)
cubeswarm_fuzz_harness(dense_export TORCH LIBS cubeswarm_gnn cubeswarm_swarm)
cubeswarm_fuzz_harness(controller_weights LIBS cubeswarm_swarm)
