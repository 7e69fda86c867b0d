# Runs a command that must fail with a given message (the bad-input tests of
# the firmware build: a strip height that does not divide, a RAM budget
# exceeded). Usage:
#   cmake -DCMD="a;b;c" -DEXPECT=REGEX [-DWORKDIR=DIR] [-DERROR_LINES=N] -P expect_failure.cmake
# Passes only if the command exits non-zero and its output matches REGEX
# (and, with ERROR_LINES, has exactly N lines saying "error:").
if(WORKDIR)
  file(REMOVE_RECURSE "${WORKDIR}")
  file(MAKE_DIRECTORY "${WORKDIR}")
endif()
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
string(REGEX MATCH "${EXPECT}" hit "${out}")
if(rc EQUAL 0)
  message(FATAL_ERROR "expected a failure, but the command succeeded:\n${out}")
elseif(NOT hit)
  message(FATAL_ERROR "the command failed (${rc}) without the message '${EXPECT}':\n${out}")
endif()
if(DEFINED ERROR_LINES)
  string(REGEX MATCHALL "[^\n]*error:[^\n]*" lines "${out}")
  list(LENGTH lines n)
  if(NOT n EQUAL ERROR_LINES)
    message(FATAL_ERROR "expected ${ERROR_LINES} line(s) saying 'error:', got ${n}:\n${out}")
  endif()
endif()
message(STATUS "failed as expected: ${hit}")
if(WORKDIR)
  file(REMOVE_RECURSE "${WORKDIR}")
endif()
