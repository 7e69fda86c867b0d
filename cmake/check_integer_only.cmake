# Fails if code that reaches the device uses floating point, the heap or
# exceptions: the integer core, the shaders and the display protocols.
# Usage: cmake -DROOT=<repo> -P cmake/check_integer_only.cmake
file(GLOB_RECURSE sources
  ${ROOT}/firmware/include/qraster/*.h ${ROOT}/firmware/src/*.cpp
  ${ROOT}/firmware/display/*.cpp ${ROOT}/shaders_cpp/*.h)
set(bad 0)
foreach(f IN LISTS sources)
  file(STRINGS ${f} lines)
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    string(REGEX REPLACE "//.*$" "" code "${line}")
    if(code MATCHES "(^|[^A-Za-z0-9_])(float|double|malloc|calloc|realloc|free|new|delete|throw|try|catch|dynamic_cast|typeid)([^A-Za-z0-9_]|$)")
      message(SEND_ERROR "${f}:${n}: not allowed in device code: ${line}")
      set(bad 1)
    endif()
  endforeach()
endforeach()
list(LENGTH sources count)
if(bad)
  message(FATAL_ERROR "device code must be integer-only, heap-free and exception-free")
endif()
message(STATUS "${count} device source files: integer-only, no heap, no exceptions")
