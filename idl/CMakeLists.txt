# --- DDS topic types: fastddsgen at build time, into the build tree --------
set(SUSPENSION_IDL_FILES
  Common SensorSample DamperCommand CornerState CornerFault
  SupervisorCommand VehicleMotion BodyMotion VehicleFaultState FaultClear)
set(SUSPENSION_IDL_FILES ${SUSPENSION_IDL_FILES} PARENT_SCOPE)  # common/recording embeds them

set(dds_gen_dir "${CMAKE_CURRENT_BINARY_DIR}/gen/suspension_dds")
file(MAKE_DIRECTORY "${dds_gen_dir}")
set(dds_sources)
foreach(name IN LISTS SUSPENSION_IDL_FILES)
  set(idl "${CMAKE_CURRENT_SOURCE_DIR}/dds/${name}.idl")
  set(outputs
    "${dds_gen_dir}/${name}.h" "${dds_gen_dir}/${name}.cxx"
    "${dds_gen_dir}/${name}PubSubTypes.h" "${dds_gen_dir}/${name}PubSubTypes.cxx")
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND "${FASTDDSGEN}" -replace -cs -I "${CMAKE_CURRENT_SOURCE_DIR}/dds"
            -d "${dds_gen_dir}" "${idl}"
    DEPENDS "${idl}" "${CMAKE_CURRENT_SOURCE_DIR}/dds/Common.idl"
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND dds_sources ${outputs})
endforeach()

# Generated code: no project warnings, never -Werror (not ours to fix).
add_library(suspension_dds_types STATIC ${dds_sources})
target_include_directories(suspension_dds_types SYSTEM PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/gen>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(suspension_dds_types PUBLIC fastcdr fastrtps)
set_target_properties(suspension_dds_types PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME topic_types)
install(DIRECTORY "${dds_gen_dir}/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/suspension_dds FILES_MATCHING PATTERN "*.h")
add_library(suspension::dds_types ALIAS suspension_dds_types)

# --- Protobuf schemas: configuration, scenarios, reports, snapshots --------
set(SUSPENSION_PROTO_FILES limits faults vehicle_config scenario report estimator_snapshot fault_memory
                           supervisor_snapshot)
set(proto_root "${CMAKE_CURRENT_SOURCE_DIR}/proto")
set(proto_gen_dir "${CMAKE_CURRENT_BINARY_DIR}/gen")
set(proto_sources)
set(proto_inputs)
foreach(name IN LISTS SUSPENSION_PROTO_FILES)
  list(APPEND proto_inputs "${proto_root}/suspension/${name}.proto")
endforeach()
foreach(name IN LISTS SUSPENSION_PROTO_FILES)
  set(outputs "${proto_gen_dir}/suspension/${name}.pb.h" "${proto_gen_dir}/suspension/${name}.pb.cc")
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND protobuf::protoc -I "${proto_root}" --cpp_out "${proto_gen_dir}"
            "${proto_root}/suspension/${name}.proto"
    DEPENDS ${proto_inputs} protobuf::protoc
    COMMENT "protoc ${name}.proto"
    VERBATIM)
  list(APPEND proto_sources ${outputs})
endforeach()
add_library(suspension_proto STATIC ${proto_sources})
target_include_directories(suspension_proto SYSTEM PUBLIC
  "$<BUILD_INTERFACE:${proto_gen_dir}>")
target_link_libraries(suspension_proto PUBLIC protobuf::libprotobuf)
set_target_properties(suspension_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(suspension::proto ALIAS suspension_proto)
