# MCAP files (https://mcap.dev/spec), written and read against the
# published specification: no Debian package writes MCAP from C++. Plain
# bytes in, plain bytes out; nothing of DDS (common/recording knows the
# topics).
find_library(SUSPENSION_ZSTD_LIBRARY NAMES zstd REQUIRED)
find_path(SUSPENSION_ZSTD_INCLUDE zstd.h REQUIRED)
add_library(suspension_mcap STATIC crc32.cpp mcap_writer.cpp mcap_reader.cpp)
target_include_directories(suspension_mcap PUBLIC "${PROJECT_SOURCE_DIR}/common")
target_include_directories(suspension_mcap SYSTEM PRIVATE "${SUSPENSION_ZSTD_INCLUDE}")
target_link_libraries(suspension_mcap PRIVATE "${SUSPENSION_ZSTD_LIBRARY}")
suspension_warnings(suspension_mcap)
add_library(suspension::mcap ALIAS suspension_mcap)
