add_library(suspension_dds participant.cpp qos.cpp profile.cpp profile_text.cpp)
target_include_directories(suspension_dds PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_link_libraries(suspension_dds PUBLIC suspension::dds_types fastrtps fastcdr)
target_compile_definitions(suspension_dds PRIVATE
  SUSPENSION_SOURCE_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  SUSPENSION_INSTALL_DEPLOY_DIR="${CMAKE_INSTALL_FULL_DATADIR}/suspension")
suspension_warnings(suspension_dds)
add_library(suspension::dds ALIAS suspension_dds)
