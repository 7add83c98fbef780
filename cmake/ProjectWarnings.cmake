# Warnings for the project's own targets. Generated code (fastddsgen, protoc)
# lives in its own targets and does not call this: it is not ours to fix.
function(suspension_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
    -Wimplicit-fallthrough -Wformat=2)
  if(SUSPENSION_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
