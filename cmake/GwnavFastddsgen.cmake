# gwnav_fastddsgen(OUT_SOURCES OUT_DIR IDL_FILE...)
# Runs Debian's fastddsgen (2.3.0, for Fast DDS 2.9) on each IDL file at build time.
# -replace is essential: without it fastddsgen silently keeps stale generated files.
# The output folder is created first: fastddsgen fails (rc 255) on a missing -d folder.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

function(gwnav_fastddsgen out_sources out_dir)
  set(sources)
  foreach(idl IN LISTS ARGN)
    get_filename_component(idl_abs ${idl} ABSOLUTE)
    get_filename_component(stem ${idl} NAME_WE)
    set(generated
      ${out_dir}/${stem}.h ${out_dir}/${stem}.cxx
      ${out_dir}/${stem}PubSubTypes.h ${out_dir}/${stem}PubSubTypes.cxx)
    add_custom_command(
      OUTPUT ${generated}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir} ${out_dir}/fastddsgen_tmp
      # Its preprocessor's temporary files in the build tree, not in /tmp, and no JVM perf
      # data folder (/tmp/hsperfdata_USER) either.
      COMMAND ${CMAKE_COMMAND} -E env JAVA_TOOL_OPTIONS=-XX:-UsePerfData
              ${FASTDDSGEN_EXECUTABLE} -replace -cs -t ${out_dir}/fastddsgen_tmp -d ${out_dir}
              ${idl_abs}
      DEPENDS ${idl_abs}
      COMMENT "fastddsgen ${stem}.idl"
      VERBATIM)
    list(APPEND sources ${generated})
  endforeach()
  set(${out_sources} ${sources} PARENT_SCOPE)
endfunction()
