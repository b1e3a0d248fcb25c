# The library, one folder per layer (ARCHITECTURE.md): core -> mesh -> rig ->
# gltf -> correction -> output -> formats (one folder per output format and
# their registry) -> bake (the engine) -> farm, diff, info. Public headers are in include/volskin;
# everything under volskin/ is private (included as "layer/file.h").

# CGAL is slow to compile: it is confined to the oracle and the hole filling,
# built as their own object library so that edits elsewhere never recompile it.
add_library(volskin_cgal OBJECT volskin/mesh/exact_volume.cpp volskin/mesh/hole_filling.cpp
  volskin/mesh/self_intersections.cpp)
target_include_directories(volskin_cgal PRIVATE include volskin)
target_link_libraries(volskin_cgal PRIVATE CGAL::CGAL)
set_target_properties(volskin_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(volskin STATIC
  volskin/core/file_util.cpp
  volskin/core/float_format.cpp
  volskin/core/frame_list.cpp

  volskin/mesh/components.cpp
  volskin/mesh/exact_sum.cpp
  volskin/mesh/fast_exact_kernels.cpp
  volskin/mesh/fast_exact_volume.cpp
  volskin/mesh/normals.cpp
  volskin/mesh/topology.cpp
  volskin/mesh/volume.cpp
  volskin/mesh/weld.cpp

  volskin/rig/animation.cpp
  volskin/rig/blended_skinning.cpp
  volskin/rig/clip_list.cpp
  volskin/rig/character_topology.cpp
  volskin/rig/skeleton.cpp
  volskin/rig/cor_centers.cpp
  volskin/rig/polar_decomposition.cpp
  volskin/rig/skinner.cpp
  volskin/rig/skinning.cpp

  volskin/gltf/accessor.cpp
  volskin/gltf/build_animations.cpp
  volskin/gltf/build_meshes.cpp
  volskin/gltf/build_skeleton.cpp
  volskin/gltf/diagnose.cpp
  volskin/gltf/document.cpp
  volskin/gltf/document_edit.cpp
  volskin/gltf/json_view.cpp
  volskin/gltf/images.cpp
  volskin/gltf/json_check.cpp
  volskin/gltf/json_parse.cpp
  volskin/gltf/reader.cpp
  volskin/gltf/static_mesh.cpp
  volskin/gltf/vertex_scalar.cpp

  volskin/correction/bend.cpp
  volskin/correction/contact.cpp
  volskin/correction/corrector.cpp
  volskin/correction/gamma.cpp
  volskin/correction/joint_regions.cpp
  volskin/correction/smooth_system.cpp
  volskin/correction/small_solves.cpp
  volskin/correction/solve_axis.cpp
  volskin/correction/solve_normal.cpp
  volskin/correction/solve_smooth.cpp
  volskin/correction/surface_terms.cpp
  volskin/correction/target_volume.cpp

  volskin/output/axes_sink.cpp
  volskin/output/bake_folder.cpp
  volskin/output/frame_reader.cpp
  volskin/output/glb_builder.cpp
  volskin/output/glb_sequence.cpp
  volskin/output/gltf_appearance.cpp
  volskin/output/obj_materials.cpp
  volskin/output/obj_reader.cpp
  volskin/output/report.cpp

  volskin/formats/registry.cpp
  volskin/formats/frame_files.cpp
  volskin/formats/glb/descriptor.cpp
  volskin/formats/glb/glb_sink.cpp
  volskin/formats/obj/descriptor.cpp
  volskin/formats/obj/obj_sink.cpp
  volskin/formats/obj/obj_writer.cpp
  volskin/formats/pc2mdd/descriptor.cpp
  volskin/formats/pc2mdd/diff_point_cache.cpp
  volskin/formats/pc2mdd/point_cache_format.cpp
  volskin/formats/pc2mdd/point_cache_mesh.cpp
  volskin/formats/pc2mdd/point_cache_sink.cpp
  volskin/formats/rig/descriptor.cpp
  volskin/formats/rig/farm_rig.cpp
  volskin/formats/rig/clips_rig.cpp
  volskin/formats/rig/rig_axes.cpp
  volskin/formats/rig/rig_frames.cpp
  volskin/formats/rig/rig_edit.cpp
  volskin/formats/rig/rig_marker.cpp
  volskin/formats/rig/rig_replay.cpp
  volskin/formats/rig/rig_sink.cpp
  volskin/formats/rig/rig_skin_weights.cpp
  volskin/formats/rig/rig_targets.cpp
  volskin/formats/rig/rig_weights.cpp
  volskin/formats/rig/rig_writer.cpp
  volskin/formats/vat/descriptor.cpp
  volskin/formats/vat/exr_read.cpp
  volskin/formats/vat/exr_stream.cpp
  volskin/formats/vat/farm_vat.cpp
  volskin/formats/vat/vat_layout.cpp
  volskin/formats/vat/vat_reader.cpp
  volskin/formats/vat/vat_sink.cpp
  volskin/formats/vat/vat_writer.cpp

  volskin/bake/bake.cpp
  volskin/bake/bake_model.cpp
  volskin/bake/baker.cpp
  volskin/bake/option_names.cpp
  volskin/bake/options_json.cpp
  volskin/bake/bake_estimate.cpp
  volskin/bake/memory_bake.cpp
  volskin/bake/work_limits.cpp
  volskin/bake/bake_warnings.cpp
  volskin/bake/frame_checks.cpp
  volskin/bake/frame_evaluator.cpp
  volskin/bake/output_guard.cpp
  volskin/bake/frame_selection.cpp
  volskin/bake/frame_pool.cpp
  volskin/bake/misplaced_volume.cpp
  volskin/bake/quality.cpp

  volskin/farm/chunk_frames.cpp
  volskin/farm/farm_checks.cpp
  volskin/farm/farm_frames.cpp
  volskin/farm/farm_merge.cpp
  volskin/farm/farm_plan.cpp

  volskin/diff/diff.cpp
  volskin/diff/diff_side.cpp

  volskin/info/info.cpp

  volskin/report_html/bake_data.cpp
  volskin/report_html/bake_page.cpp
  volskin/report_html/diff_page.cpp
  volskin/report_html/html_page.cpp
  volskin/report_html/svg_plot.cpp
  ${PROJECT_BINARY_DIR}/generated/report_assets.cpp
  $<TARGET_OBJECTS:volskin_cgal>
)
add_library(volskin::volskin ALIAS volskin)
# The HTML report inlines three.js (third_party/three, MIT: the module, the
# EXR loader and its inflate, the glTF loader) and its viewer script into the page: they become
# string constants here, at configure time (a change to one re-runs CMake).
set(volskin_report_assets three/three.module.min.js:kThreeModuleJs three/EXRLoader.js:kExrLoaderJs
    three/fflate.module.js:kFflateJs three/GLTFLoader.js:kGltfLoaderJs
    three/BufferGeometryUtils.js:kBufferGeometryUtilsJs ../lib/volskin/report_html/viewer.js:kViewerJs)
set(volskin_assets_cpp "// Generated by lib/CMakeLists.txt: do not edit.\nnamespace volskin {\n")
foreach(asset IN LISTS volskin_report_assets)
  string(REPLACE ":" ";" asset ${asset})
  list(GET asset 0 asset_file)
  list(GET asset 1 asset_name)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/third_party/${asset_file})
  file(READ ${PROJECT_SOURCE_DIR}/third_party/${asset_file} asset_text)
  string(APPEND volskin_assets_cpp "extern const char* const ${asset_name};\n"
         "const char* const ${asset_name} = R\"VSKJS(${asset_text})VSKJS\";\n")
endforeach()
file(WRITE ${PROJECT_BINARY_DIR}/generated/report_assets.cpp.new "${volskin_assets_cpp}}\n")
configure_file(${PROJECT_BINARY_DIR}/generated/report_assets.cpp.new ${PROJECT_BINARY_DIR}/generated/report_assets.cpp
               COPYONLY)
# volskin/version.h is generated from project(VERSION) (cmake/version.h.in).
set(VOLSKIN_GENERATED_INCLUDE ${PROJECT_BINARY_DIR}/include CACHE INTERNAL "")
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in ${VOLSKIN_GENERATED_INCLUDE}/volskin/version.h @ONLY)
target_include_directories(volskin
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${VOLSKIN_GENERATED_INCLUDE}>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE volskin)
# The public headers use designated initialisers.
target_compile_features(volskin PUBLIC cxx_std_20)
# Static library: its private dependencies still reach the final link (the
# installed package finds them again: cmake/volskinConfig.cmake.in). Eigen is
# header-only and private: hidden from the package.
target_link_libraries(volskin PRIVATE TinyGLTF::TinyGLTF CGAL::CGAL $<BUILD_INTERFACE:Eigen3::Eigen> Threads::Threads)
# OpenEXR 3.1 (Debian 12 libopenexr-dev) ships a CMake package config;
# OpenEXR::OpenEXR brings Imath, Iex, IlmThread and zlib. Its headers stay
# inside lib/volskin/formats/vat/*.cpp.
find_package(OpenEXR 3 CONFIG REQUIRED)
target_link_libraries(volskin PRIVATE OpenEXR::OpenEXR)
target_compile_options(volskin PRIVATE -Wall -Wextra)

if(VOLSKIN_QUICK_BUILD)
  include(${PROJECT_SOURCE_DIR}/cmake/quick_build.cmake)
  volskin_unity_groups(volskin)
  volskin_unity_groups(volskin_cgal)
endif()
