# VOLSKIN_QUICK_BUILD (scripts/demo.sh): the library compiled as a few unity
# translation units grouped by folder, so that each heavy header is parsed,
# and the templates it brings instantiated and optimised, in as few of them as
# possible: nlohmann::json, tinygltf and OpenEXR meet in one (io), Eigen in
# the light layers' (model), CGAL in its own (volskin_cgal's one group). A
# source's group comes from its folder (any folder not named here: io) or its
# file name, so files that move or are added need no line here. The hot
# loops (skinning, correction, volume) are model's and CGAL's, at -O2; the other
# groups are read-once and write-once code, at -O1 (40 % less CPU time for the io unit;
# the same numbers: no fast-math or contracted FMAs at either level).
set(volskin_unity_hot_groups model)
set(volskin_unity_folder_groups core=model mesh=model rig=model correction=model report_html=report)
# Files whose anonymous-namespace helpers are named like another's of their
# folder's group (idx, field, number, num, the json alias): a group without one.
set(volskin_unity_file_groups build_skeleton.cpp=model frame_checks.cpp=model info.cpp=model
    build_meshes.cpp=report rig_writer.cpp=report
    # bake/'s per-frame code (the evaluator, the shape measures, the workers): hot, with the model.
    frame_evaluator.cpp=model quality.cpp=model misplaced_volume.cpp=model frame_pool.cpp=model)

function(volskin_unity_group_of src out)
  set(group io)
  if(IS_ABSOLUTE ${src})  # generated: the report's assets
    set(group report)
  endif()
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(name ${src} NAME)
  foreach(pair IN LISTS volskin_unity_folder_groups volskin_unity_file_groups)
    string(REPLACE "=" ";" pair ${pair})
    list(GET pair 0 key)
    list(GET pair 1 to)
    if(dir MATCHES "(^|/)volskin/${key}$" OR name STREQUAL key)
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
      if(NOT group IN_LIST volskin_unity_hot_groups)
        # -O1 on the unity source itself (CMake's name for it): on a member
        # file it would take that file out of the unit.
        set_property(SOURCE ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/${target}.dir/Unity/unity_${target}_${group}_cxx.cxx
                     PROPERTY COMPILE_OPTIONS -O1)
      endif()
    endif()
  endforeach()
endfunction()
