# The topic catalog (names, types, QoS) on its own: plain Fast DDS, no
# project glue, exported for other domains (find_package(SuspensionTopics)).
add_library(suspension_topics STATIC qos.cpp)
target_include_directories(suspension_topics PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/common>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_link_libraries(suspension_topics PUBLIC suspension::dds_types fastrtps fastcdr)
set_target_properties(suspension_topics PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME topics)
suspension_warnings(suspension_topics)
add_library(suspension::topics ALIAS suspension_topics)

# Participants from profiles, typed readers and writers.
find_package(OpenSSL REQUIRED)
add_library(suspension_dds participant.cpp profile.cpp profile_text.cpp security_files.cpp)
target_include_directories(suspension_dds PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_dds PUBLIC suspension::topics suspension::dds_types suspension::bus fastrtps fastcdr
                      PRIVATE OpenSSL::Crypto)
target_compile_definitions(suspension_dds PRIVATE
  SUSPENSION_SOURCE_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  SUSPENSION_INSTALL_DEPLOY_DIR="${CMAKE_INSTALL_FULL_DATADIR}/suspension")
suspension_warnings(suspension_dds)
add_library(suspension::dds ALIAS suspension_dds)

install(FILES qos.h topic_catalog.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/suspension_dds)
