# ctest's lint.clang_format: every C/C++ source of the project is as
# clang-format (the project's .clang-format) writes it. Run as
#   cmake -DSOURCE_DIR=<top> -DCLANG_FORMAT=<path> -P CheckFormat.cmake
# It lists the files that differ and fails; `clang-format -i FILE` mends one.
if(NOT SOURCE_DIR OR NOT CLANG_FORMAT)
  message(FATAL_ERROR "CheckFormat.cmake: SOURCE_DIR and CLANG_FORMAT are required")
endif()
set(files)
foreach(dir rt hal drivers host proto tests)
  file(GLOB_RECURSE found LIST_DIRECTORIES false
       "${SOURCE_DIR}/${dir}/*.cpp" "${SOURCE_DIR}/${dir}/*.hpp"
       "${SOURCE_DIR}/${dir}/*.c" "${SOURCE_DIR}/${dir}/*.h")
  list(APPEND files ${found})
endforeach()
# npm's packages for the browser tests are not ours.
list(FILTER files EXCLUDE REGEX "/node_modules/")
list(LENGTH files count)
if(count EQUAL 0)
  message(FATAL_ERROR "CheckFormat.cmake: no sources under ${SOURCE_DIR}")
endif()
execute_process(
  COMMAND "${CLANG_FORMAT}" --dry-run --Werror ${files}
  WORKING_DIRECTORY "${SOURCE_DIR}"
  RESULT_VARIABLE rc
  ERROR_VARIABLE diagnostics)
if(NOT rc EQUAL 0)
  string(REGEX MATCHALL "[^\n]*: error: code should be clang-formatted" lines "${diagnostics}")
  set(bad)
  foreach(line ${lines})
    string(REGEX REPLACE ":[0-9]+:[0-9]+: error:.*" "" file "${line}")
    list(APPEND bad "${file}")
  endforeach()
  list(REMOVE_DUPLICATES bad)
  list(JOIN bad "\n  " listed)
  message(FATAL_ERROR "not as clang-format writes them (clang-format -i FILE):\n  ${listed}")
endif()
message(STATUS "${count} sources as clang-format writes them")
