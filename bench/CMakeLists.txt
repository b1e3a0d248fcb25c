# Benchmarks: built with the project, run by scripts/bench.sh. Never part of ctest.
add_executable(volskin_bench bench_correction.cpp)
target_link_libraries(volskin_bench PRIVATE volskin)
target_include_directories(volskin_bench PRIVATE ${PROJECT_SOURCE_DIR}/lib/volskin)
target_compile_options(volskin_bench PRIVATE -Wall -Wextra)

add_executable(volskin_bench_exr bench_exr_stream.cpp)
target_link_libraries(volskin_bench_exr PRIVATE volskin)
target_include_directories(volskin_bench_exr PRIVATE ${PROJECT_SOURCE_DIR}/lib/volskin)
target_compile_options(volskin_bench_exr PRIVATE -Wall -Wextra)

add_executable(volskin_bench_skinning bench_skinning.cpp)
target_link_libraries(volskin_bench_skinning PRIVATE volskin)
target_include_directories(volskin_bench_skinning PRIVATE ${PROJECT_SOURCE_DIR}/lib/volskin)
target_compile_options(volskin_bench_skinning PRIVATE -Wall -Wextra)

add_executable(volskin_bench_exact_volume bench_exact_volume.cpp)
target_link_libraries(volskin_bench_exact_volume PRIVATE volskin CGAL::CGAL)
target_include_directories(volskin_bench_exact_volume PRIVATE ${PROJECT_SOURCE_DIR}/lib/volskin)
target_compile_options(volskin_bench_exact_volume PRIVATE -Wall -Wextra)

add_executable(volskin_make_character make_character.cpp)
target_link_libraries(volskin_make_character PRIVATE volskin)
target_include_directories(volskin_make_character PRIVATE ${PROJECT_SOURCE_DIR}/lib/volskin)
target_compile_options(volskin_make_character PRIVATE -Wall -Wextra)

add_executable(volskin_bench_writers bench_writers.cpp)
target_link_libraries(volskin_bench_writers PRIVATE volskin)
target_include_directories(volskin_bench_writers PRIVATE ${PROJECT_SOURCE_DIR}/lib/volskin)
target_compile_options(volskin_bench_writers PRIVATE -Wall -Wextra -Wno-missing-field-initializers)

add_executable(volskin_bench_frame bench_frame.cpp)
target_link_libraries(volskin_bench_frame PRIVATE volskin)
target_include_directories(volskin_bench_frame PRIVATE ${PROJECT_SOURCE_DIR}/lib/volskin)
target_compile_options(volskin_bench_frame PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
