# volskin's examples: a project of its own, built against the *installed*
# package (docs/LIBRARY.md):
#   cmake --install build --prefix /tmp/volskin
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/tmp/volskin
#   cmake --build build-examples
#   build-examples/bake_drifts testdata/elbow.gltf
# The suite does the same (tests/package_test.sh).
cmake_minimum_required(VERSION 3.18)
project(volskin_examples LANGUAGES CXX)

find_package(volskin 0.1 CONFIG REQUIRED)
message(STATUS "volskin ${volskin_VERSION} from ${volskin_DIR}")

# Load a character, bake 10 frames in memory, print each frame's drift.
add_executable(bake_drifts bake_drifts.cpp)
target_link_libraries(bake_drifts PRIVATE volskin::volskin)

# Stream the frames of a bake to a callback as they are finished.
add_executable(stream_frames stream_frames.cpp)
target_link_libraries(stream_frames PRIVATE volskin::volskin)

# Set a character up once (volskin::Baker) and bake each of its clips.
add_executable(bake_clips bake_clips.cpp)
target_link_libraries(bake_clips PRIVATE volskin::volskin)
