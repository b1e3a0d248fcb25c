# VOLSKIN_QUICK_BUILD (scripts/demo.sh): the library compiled as a few unity
# translation units grouped by folder, so that each heavy header is parsed,
# and the templates it brings instantiated and optimised, in as few of them as
# possible: nlohmann::json, tinygltf and OpenEXR meet in one (io), Eigen in
# the light layers' (model), CGAL in its own. A source's group comes from its
# folder, so files that move or are added land in a group with no list to edit.
set(volskin_unity_folder_groups core=model mesh=model rig=model correction=model gltf=io output=io
    formats=io bake=io report_html=report)
# Files whose anonymous-namespace helpers are named like another's of their
# folder's group (idx, field, number, num, the json alias): a group without one.
set(volskin_unity_moved_files gltf/build_skeleton.cpp=model bake/frame_checks.cpp=model bake/info.cpp=model
    gltf/build_meshes.cpp=report formats/rig/rig_writer.cpp=report)

function(volskin_unity_group_of src out)
  set(group report)  # generated sources (the report's assets)
  foreach(pair IN LISTS volskin_unity_folder_groups volskin_unity_moved_files)
    string(REPLACE "=" ";" pair ${pair})
    list(GET pair 0 path)
    list(GET pair 1 to)
    if(src MATCHES "(^|/)volskin/${path}(/|$)")
      set(group ${to})
    endif()
  endforeach()
  set(${out} ${group} PARENT_SCOPE)
endfunction()

function(volskin_unity_groups target)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  target_compile_options(${target} PRIVATE -O2)
  get_target_property(sources ${target} SOURCES)
  foreach(src IN LISTS sources)
    if(NOT src MATCHES "^\\$<")  # not $<TARGET_OBJECTS:volskin_cgal>
      volskin_unity_group_of(${src} group)
      set_property(SOURCE ${src} PROPERTY UNITY_GROUP ${target}_${group})
    endif()
  endforeach()
endfunction()
