add_executable(volskin_cli main.cpp bake_command.cpp bake_output.cpp diff_command.cpp info_command.cpp merge_command.cpp plan_command.cpp report_command.cpp usage_errors.cpp)
set_target_properties(volskin_cli PROPERTIES OUTPUT_NAME volskin)
target_link_libraries(volskin_cli PRIVATE volskin CLI11::CLI11)
target_compile_options(volskin_cli PRIVATE -Wall -Wextra)
if(VOLSKIN_QUICK_BUILD)  # see the top-level CMakeLists.txt
  set_target_properties(volskin_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  target_compile_options(volskin_cli PRIVATE -O1)  # argument parsing: cold code, CLI11 compiles in 2/3 of the time
endif()
