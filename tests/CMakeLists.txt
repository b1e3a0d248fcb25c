include(${doctest_DIR}/doctest.cmake)

add_executable(volskin_tests
  main.cpp
  test_support.cpp
  animation_test.cpp
  volume_test.cpp
  topology_test.cpp
  loader_test.cpp
  errors_test.cpp
  bake_test.cpp
  cli_test.cpp
  correction_test.cpp
  diff_test.cpp
  cli_gltf_test.cpp
  gltf_out_test.cpp
  mesh/fast_exact_volume_test.cpp
)
target_link_libraries(volskin_tests PRIVATE volskin doctest::doctest)
target_include_directories(volskin_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # test_support.h from subfolders
target_compile_definitions(volskin_tests PRIVATE
  VOLSKIN_TESTDATA="${PROJECT_SOURCE_DIR}/testdata"
  VOLSKIN_SHARED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/assets"
  VOLSKIN_CLI="$<TARGET_FILE:volskin_cli>"
  VOLSKIN_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
target_compile_definitions(volskin_tests PRIVATE
  VOLSKIN_VALIDATOR_DIR="${PROJECT_BINARY_DIR}/tools/validator"
  VOLSKIN_SCRIPTS="${PROJECT_SOURCE_DIR}/scripts")
add_dependencies(volskin_tests volskin_cli)
doctest_discover_tests(volskin_tests)
