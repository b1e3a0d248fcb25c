# CGAL is slow to compile: it is confined to exact_volume.cpp, built as its own
# small object library so that edits elsewhere never recompile it.
add_library(volskin_exact OBJECT volskin/exact_volume.cpp volskin/hole_filling.cpp)
target_include_directories(volskin_exact PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(volskin_exact PUBLIC CGAL::CGAL)
set_target_properties(volskin_exact PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(volskin STATIC
  volskin/accessor.cpp
  volskin/animation.cpp
  volskin/bake.cpp
  volskin/correction.cpp
  volskin/diff.cpp
  volskin/file_util.cpp
  volskin/float_format.cpp
  volskin/frame_reader.cpp
  volskin/gltf_diagnose.cpp
  volskin/gltf_reader.cpp
  volskin/info.cpp
  volskin/normals.cpp
  volskin/obj_reader.cpp
  volskin/obj_writer.cpp
  volskin/report.cpp
  volskin/skeleton.cpp
  volskin/skinning.cpp
  volskin/topology.cpp
  volskin/volume.cpp
  volskin/gltf_images.cpp
  volskin/glb_sequence.cpp
  volskin/rig_writer.cpp
  volskin/mesh/exact_sum.cpp
  volskin/mesh/fast_exact_volume.cpp
  $<TARGET_OBJECTS:volskin_exact>
)
target_include_directories(volskin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(volskin PUBLIC TinyGLTF::TinyGLTF CGAL::CGAL Threads::Threads)
target_compile_options(volskin PRIVATE -Wall -Wextra)
