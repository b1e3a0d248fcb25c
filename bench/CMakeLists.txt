# Benchmarks: built with the project, run by scripts/bench.sh. Never part of ctest.
add_executable(volskin_bench bench_correction.cpp)
target_link_libraries(volskin_bench PRIVATE volskin)
target_compile_options(volskin_bench PRIVATE -Wall -Wextra)
add_executable(volskin_bench_exact_volume bench_exact_volume.cpp)
target_link_libraries(volskin_bench_exact_volume PRIVATE volskin)
target_compile_options(volskin_bench_exact_volume PRIVATE -Wall -Wextra)
