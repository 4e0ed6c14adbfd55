include(GoogleTest)
# One test executable per library, sources mirroring lib/. Tests that take more than a few seconds
# live in *_slow executables and carry the ctest label "slow".
function(cubeswarm_test name)
  cmake_parse_arguments(T "SLOW" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/lib ${CMAKE_SOURCE_DIR}/tests)
  if(T_SLOW)
    gtest_discover_tests(${name} PROPERTIES LABELS slow DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

foreach(dir graph env gnn ppo swarm tools fuzz)
  add_subdirectory(${dir})
endforeach()
