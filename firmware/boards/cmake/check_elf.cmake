# Symbol check and size of a firmware ELF (or any object/archive nm reads):
#   cmake -DNM=arm-none-eabi-nm -DELF=file [-DSIZE=arm-none-eabi-size] [-DEXPECT_REJECT=ON] -P check_elf.cmake
# Fails if the file defines or references a symbol of software floating point
# (__aeabi_f*, __aeabi_d*, __aeabi_[dfi]*2* conversions and the other
# int<->float conversions, libgcc's soft-float routines), of the heap (malloc,
# free, _sbrk, ...) or of C++ exceptions (__cxa_throw, __gxx_personality*).
# With EXPECT_REJECT it succeeds only if such a symbol is found (the canary test).
foreach(v NM ELF)
  if(NOT ${v})
    message(FATAL_ERROR "check_elf.cmake: -D${v}=... is required")
  endif()
endforeach()
if(NOT EXISTS "${ELF}")
  message(FATAL_ERROR "${ELF}: no such file")
endif()
execute_process(COMMAND ${NM} "${ELF}" OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${ELF}: ${NM} failed: ${err}")
endif()

set(forbidden
  "^__aeabi_[fd]"                   # float/double arithmetic, comparisons, f2*/d2* conversions
  "^__aeabi_[dfi].*2"               # i2f, i2d, ...
  "^__aeabi_u?[il]2[fd]$"           # ui2f, ui2d, l2f, l2d, ul2f, ul2d
  "^__aeabi_h2f|^__aeabi_f2h"
  "^__(add|sub|mul|div|neg|cmp|unord|eq|ne|lt|le|gt|ge)[sd]f[23]$"
  "^__fix(uns)?[sd]f[sd]i$" "^__float(un)?[sd]i[sd]f$" "^__(extend|trunc)[sd]f[sd]f2$"
  "^_?malloc$" "^_malloc_r$" "^free$" "^_free_r$" "^calloc$" "^_calloc_r$" "^realloc$" "^_realloc_r$" "^_sbrk(_r)?$"
  "^__cxa_throw$" "^__cxa_allocate_exception$" "^__gxx_personality")
string(REPLACE "\n" ";" lines "${out}")
set(bad "")
set(count 0)
foreach(line IN LISTS lines)
  if(NOT line MATCHES "^[0-9a-fA-F]* *[A-Za-z] ([^ ]+)$")
    continue()
  endif()
  set(sym "${CMAKE_MATCH_1}")
  math(EXPR count "${count} + 1")
  foreach(re IN LISTS forbidden)
    if(sym MATCHES "${re}")
      list(APPEND bad "${sym}")
      break()
    endif()
  endforeach()
endforeach()
list(REMOVE_DUPLICATES bad)
get_filename_component(name "${ELF}" NAME)

if(EXPECT_REJECT)
  if(bad)
    message(STATUS "${name}: rejected as it must be (${bad})")
    return()
  endif()
  message(FATAL_ERROR "${name}: expected forbidden symbols, found none among ${count}: the check is broken")
endif()
if(count EQUAL 0)
  message(FATAL_ERROR "${name}: ${NM} listed no symbols: cannot check")
endif()
if(bad)
  string(REPLACE ";" ", " list "${bad}")
  message(FATAL_ERROR "${name}: forbidden symbols (float, heap or exceptions): ${list}")
endif()

if(SIZE)
  execute_process(COMMAND ${SIZE} "${ELF}" OUTPUT_VARIABLE sz RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: ${SIZE} failed")
  endif()
  string(REGEX MATCH "\n *([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" m "${sz}")
  math(EXPR flash "${CMAKE_MATCH_1} + ${CMAKE_MATCH_2}")
  math(EXPR ram "${CMAKE_MATCH_2} + ${CMAKE_MATCH_3}")
  string(STRIP "${sz}" sz)
  message(STATUS "${name}: symbols ok (${count}); flash ${flash} B (text+data), RAM ${ram} B (data+bss+stack)\n${sz}")
else()
  message(STATUS "${name}: symbols ok (${count})")
endif()
