# The bus as MCAP (issue 26): every topic of the catalog a channel, its
# messages the CDR the writers sent, its schema the topic's IDL made
# self-contained (the preprocessor resolves the #include, as the MCAP
# registry's "omgidl" encoding asks).
set(idl_dir "${PROJECT_SOURCE_DIR}/idl/dds")
set(schema_dir "${CMAKE_CURRENT_BINARY_DIR}/schemas")
file(MAKE_DIRECTORY "${schema_dir}")
set(schema_files)
foreach(name IN LISTS SUSPENSION_IDL_FILES)
  if(name STREQUAL "Common")
    continue()
  endif()
  add_custom_command(
    OUTPUT "${schema_dir}/${name}.omgidl"
    COMMAND "${CMAKE_CXX_COMPILER}" -x c++ -E -P -I "${idl_dir}" "${idl_dir}/${name}.idl"
            -o "${schema_dir}/${name}.omgidl"
    DEPENDS "${idl_dir}/${name}.idl" "${idl_dir}/Common.idl"
    COMMENT "omgidl schema ${name}"
    VERBATIM)
  list(APPEND schema_files "${schema_dir}/${name}.omgidl")
endforeach()
add_custom_command(
  OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/topic_schemas.cpp"
  COMMAND "${CMAKE_COMMAND}" -DSCHEMA_DIR=${schema_dir} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/topic_schemas.cpp
          -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake"
  DEPENDS ${schema_files} "${CMAKE_CURRENT_SOURCE_DIR}/embed_schemas.cmake"
  COMMENT "topic_schemas.cpp"
  VERBATIM)

add_library(suspension_recording STATIC bus_recording.cpp
                                        "${CMAKE_CURRENT_BINARY_DIR}/topic_schemas.cpp")
target_include_directories(suspension_recording PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_recording PUBLIC suspension::mcap suspension::topics suspension::dds_types)
suspension_warnings(suspension_recording)
add_library(suspension::recording ALIAS suspension_recording)
