#pragma once
// The IDL of each topic file (idl/dds/<file>.idl) as one self-contained
// OMG IDL text, without preprocessor directives: the "omgidl" schema of the
// MCAP registry, generated at build time (embed_schemas.cmake).

#include <string_view>

namespace suspension::recording {

// nullptr for a file that is not a topic's.
const char* omgidl_schema(std::string_view idl_file);

}  // namespace suspension::recording
