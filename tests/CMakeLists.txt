include(${doctest_DIR}/doctest.cmake)

# Tests mirror the library's folders; end-to-end tests of the CLI are in cli/.
add_executable(volskin_tests
  main.cpp
  test_support.cpp
  core/file_util_test.cpp
  core/float_format_test.cpp
  core/frame_list_test.cpp
  mesh/fast_exact_volume_test.cpp
  mesh/topology_test.cpp
  mesh/volume_test.cpp
  rig/animation_test.cpp
  rig/skinner_test.cpp
  rig/skinning_api_test.cpp
  gltf/document_test.cpp
  gltf/errors_test.cpp
  gltf/loader_test.cpp
  gltf/hardening_test.cpp
  correction/correction_test.cpp
  correction/smooth_test.cpp
  correction/shape_test.cpp
  output/gltf_out_support.cpp
  output/glb_sequence_test.cpp
  formats/rig_writer_test.cpp
  output/validator_test.cpp
  formats/exr_stream_test.cpp
  formats/vat_layout_test.cpp
  formats/obj_writer_test.cpp
  formats/vat_sink_test.cpp
  formats/point_cache_test.cpp
  formats/registry_test.cpp
  bake/bake_test.cpp
  bake/memory_bake_test.cpp
  bake/baker_test.cpp
  bake/options_json_test.cpp
  bake/error_base_test.cpp
  bake/evaluator_defaults_test.cpp
  bake/exact_check_test.cpp
  bake/lean_outputs_test.cpp
  bake/bake_warnings_test.cpp
  bake/frame_pool_test.cpp
  bake/frame_selection_test.cpp
  bake/hardening_test.cpp
  bake/estimate_test.cpp
  farm/farm_test.cpp
  diff/diff_test.cpp
  diff/diff_input_test.cpp
  diff/diff_rig_test.cpp
  cli/cli_test.cpp
  cli/cli_gltf_test.cpp
  cli/cli_everyday_test.cpp
  cli/cli_hardening_test.cpp
  cli/cli_vat_test.cpp
  cli/cli_farm_test.cpp
  cli/cli_axes_farm_test.cpp
  cli/cli_farm_files_test.cpp
  cli/cli_outputs_test.cpp
  report_html/html_report_test.cpp
  cli/cli_messages_test.cpp
)
# White-box tests: the library's private headers and dependencies too.
target_include_directories(volskin_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib/volskin)
target_link_libraries(volskin_tests PRIVATE volskin doctest::doctest TinyGLTF::TinyGLTF CGAL::CGAL)
target_compile_definitions(volskin_tests PRIVATE
  VOLSKIN_TESTDATA="${PROJECT_SOURCE_DIR}/testdata"
  VOLSKIN_FUZZ_CASES="${PROJECT_SOURCE_DIR}/tests/fuzz_cases"
  VOLSKIN_SHARED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/assets"
  VOLSKIN_CLI="$<TARGET_FILE:volskin_cli>"
  VOLSKIN_SCRATCH="${CMAKE_CURRENT_BINARY_DIR}/scratch")
target_compile_definitions(volskin_tests PRIVATE
  VOLSKIN_VALIDATOR_DIR="${PROJECT_BINARY_DIR}/tools/validator"
  VOLSKIN_SCRIPTS="${PROJECT_SOURCE_DIR}/scripts")
add_dependencies(volskin_tests volskin_cli)
doctest_discover_tests(volskin_tests)

# The committed testdata/ must be exactly what scripts/dev/make_testdata.py writes, and the
# check must be able to fail (flipped byte, removed file, added file). No spaces in the
# names: with cmake_minimum_required 3.18 (CMP0110 OLD) ctest splits them into words.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME testdata_is_what_make_testdata_generates
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/dev/make_testdata.py --check)
add_test(NAME make_testdata_check_names_changed_missing_extra_files
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/dev/testdata_gen/test_check.py)

# Every relative link and image of README.md, the other top-level pages and docs/ resolves,
# anchors included (scripts/dev/check_links.py).
add_test(NAME docs_links_resolve
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/dev/check_links.py ${PROJECT_SOURCE_DIR})
add_test(NAME docs_links_check_finds_broken_links
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/dev/check_links.py --self-test)

# Picture script (scripts/tools/render_compare.py): skipped where matplotlib is missing.
add_test(NAME render_compare COMMAND "${PROJECT_SOURCE_DIR}/scripts/ci/test_render_compare.sh")
set_tests_properties(render_compare PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")

# The HTML report in headless Chromium (scripts/ci/test_html_report.py): pages load
# from file:// without console errors, plots hold the CSV, the viewer draws.
# Skipped (reason printed) where chromium or python3-websocket is missing.
add_test(NAME html_report_in_chromium
         COMMAND "${PROJECT_SOURCE_DIR}/scripts/ci/test_html_report.sh" "$<TARGET_FILE:volskin_cli>"
                 "${PROJECT_SOURCE_DIR}/testdata" "${CMAKE_CURRENT_BINARY_DIR}/scratch/html_report")
set_tests_properties(html_report_in_chromium PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:" LABELS external TIMEOUT 300)
# glb frames' shared images load in Blender (scripts/ci/test_blender_glb_images.sh); skipped
# where Blender or the shared characters are missing.
add_test(NAME blender_loads_glb_frames_with_shared_images
         COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/ci/test_blender_glb_images.sh" "$<TARGET_FILE:volskin_cli>")
set_tests_properties(blender_loads_glb_frames_with_shared_images PROPERTIES LABELS external
                     SKIP_REGULAR_EXPRESSION "SKIPPED:" TIMEOUT 300)

# ctest runs each doctest case by name, and a ';' in a name splits it into a
# filter that matches nothing (the case would silently not run).
add_test(NAME test_names_are_ctest_safe
         COMMAND sh -c "! '$<TARGET_FILE:volskin_tests>' --list-test-cases --no-version | grep -n ';'")

# A farm bake on a real single-node Slurm cluster (scripts/ci/test_slurm.sh): the
# merged chunks must be the one-machine bake byte for byte. Skipped (exit 77,
# reason printed) where slurm-wlm and munge cannot be installed or started.
add_test(NAME slurm_farm_bake COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/ci/test_slurm.sh" "$<TARGET_FILE:volskin_cli>")
set_tests_properties(slurm_farm_bake PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The Blender recipes (scripts/tools/blender/) on Debian's Blender 3.4, headless:
# point caches applied with the Mesh Cache modifier equal the OBJ bake at
# float32. Skipped (exit 77, reason printed) where blender is missing.
add_test(NAME blender_recipes COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/ci/test_recipes.sh" "$<TARGET_FILE:volskin_cli>")
set_tests_properties(blender_recipes PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS external)

# The installed package: cmake --install into a fresh prefix, then examples/
# configured on its own with find_package(volskin), built and run.
set(volskin_package_sanitize "")
if(VOLSKIN_SANITIZE)
  set(volskin_package_sanitize "-fsanitize=address,undefined")
endif()
add_test(NAME package_examples_build_against_the_installed_package
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}"
                 "${CMAKE_CURRENT_BINARY_DIR}/package_test" "${CMAKE_CXX_COMPILER}" "${CMAKE_CXX_COMPILER_LAUNCHER}"
                 "${volskin_package_sanitize}")
set_tests_properties(package_examples_build_against_the_installed_package PROPERTIES TIMEOUT 900)

# The Python module (python/, VOLSKIN_PYTHON): its pytest suite against the CLI.
# Skipped (exit 77, reason printed) where the module was not built or pytest is missing.
if(TARGET volskin_python)
  set(volskin_python_args "${VOLSKIN_PYTHON_EXE}" "${PROJECT_BINARY_DIR}/python")
else()
  set(volskin_python_args "${Python3_EXECUTABLE}" NONE)
endif()
add_test(NAME python_module
         COMMAND bash "${PROJECT_SOURCE_DIR}/python/tests/run_pytest.sh" ${volskin_python_args}
                 "$<TARGET_FILE:volskin_cli>" "${PROJECT_SOURCE_DIR}/testdata")
set_tests_properties(python_module PROPERTIES SKIP_RETURN_CODE 77 LABELS external TIMEOUT 600)

# The Blender add-on (blender/volskin_addon) baked headless in Debian's Blender 3.4, with the
# module where it was built, then with the CLI. Skipped (exit 77, reason printed) without Blender.
if(TARGET volskin_python)
  set(volskin_blender_module "${PROJECT_BINARY_DIR}/python")
else()
  set(volskin_blender_module NONE)
endif()
add_test(NAME blender_addon
         COMMAND bash "${PROJECT_SOURCE_DIR}/blender/tests/run_blender_test.sh" "$<TARGET_FILE:volskin_cli>"
                 "${volskin_blender_module}")
set_tests_properties(blender_addon PROPERTIES SKIP_RETURN_CODE 77 LABELS external TIMEOUT 600)
