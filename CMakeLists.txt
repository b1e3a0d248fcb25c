cmake_minimum_required(VERSION 3.18)
project(volskin VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)

# Built on its own (not add_subdirectory'd into another project), volskin
# builds its tests and benchmarks by default; scripts/demo.sh turns both off
# and builds only the CLI and the library it links.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(volskin_top_level ON)
else()
  set(volskin_top_level OFF)
endif()
option(VOLSKIN_BUILD_CLI "Build the volskin command-line program (needs CLI11)" ON)
option(VOLSKIN_BUILD_TESTS "Build the doctest suite (needs the CLI)" ${volskin_top_level})
option(VOLSKIN_BUILD_BENCH "Build the benchmarks (scripts/tools/bench.sh)" ${volskin_top_level})
option(VOLSKIN_INSTALL "Generate install rules for the library, its headers and its CMake package" ON)
# scripts/demo.sh's quick first build: the library and the CLI compiled as a
# few large translation units (CMake unity builds: tinygltf, nlohmann::json,
# CLI11 and the standard headers are parsed, and their inline code compiled, a
# few times instead of once per file; cmake/quick_build.cmake groups them) and
# at -O2 (the hot loops) or -O1 (the rest) instead of Release's -O3 (the same
# numbers: none allows fast-math or contracted FMAs). Off by default: an edit
# then recompiles its whole unit, and benchmarks want -O3.
option(VOLSKIN_QUICK_BUILD "Compile the library and the CLI as a few unity translation units, at -O2/-O1" OFF)
option(VOLSKIN_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(VOLSKIN_FUZZ "Build the libFuzzer target (needs clang)" OFF)
# The Python module (python/): ON, OFF, or AUTO (ON where pybind11 is found: scripts/test.sh).
set(VOLSKIN_PYTHON OFF CACHE STRING "Build the Python module (needs pybind11-dev, python3-dev): ON, OFF or AUTO")

if(VOLSKIN_FUZZ)
  # Instrument everything for coverage; the fuzz target links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(VOLSKIN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(TinyGLTF REQUIRED)
if(VOLSKIN_BUILD_TESTS AND NOT VOLSKIN_BUILD_CLI)
  message(FATAL_ERROR "VOLSKIN_BUILD_TESTS needs VOLSKIN_BUILD_CLI (the tests run the CLI): add -DVOLSKIN_BUILD_TESTS=OFF")
endif()
if(VOLSKIN_BUILD_CLI)
  find_package(CLI11 REQUIRED)
endif()
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(lib)
if(VOLSKIN_PYTHON STREQUAL "AUTO" OR VOLSKIN_PYTHON)
  add_subdirectory(python)
endif()
if(VOLSKIN_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(VOLSKIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VOLSKIN_FUZZ)
  add_executable(volskin_fuzz_loader fuzz/fuzz_loader.cpp)
  target_link_libraries(volskin_fuzz_loader PRIVATE volskin)
  target_link_options(volskin_fuzz_loader PRIVATE -fsanitize=fuzzer)
endif()

if(VOLSKIN_INSTALL)
  include(cmake/install.cmake)
endif()

if(VOLSKIN_BUILD_TESTS)
  find_package(doctest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
