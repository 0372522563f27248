# ctest's lint.dds_domains: every DDS domain a test names by number
# (startController(N), startLenientController(N), domain_id_ = N,
# "--domain", "N") is named by one place only. ctest runs the DDS tests in
# parallel, each on a domain of its own; two on one domain meet (session 11:
# a new test's controller on domain 116 answered the test that expects no
# controller there). Run as
#   cmake -DSOURCE_DIR=<top> -P CheckTestDomains.cmake
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "CheckTestDomains.cmake: SOURCE_DIR is required")
endif()
file(GLOB_RECURSE files LIST_DIRECTORIES false "${SOURCE_DIR}/tests/*.cpp"
     "${SOURCE_DIR}/tests/*.hpp")
list(FILTER files EXCLUDE REGEX "/node_modules/")
set(pattern
    "(startController|startLenientController)\\(([0-9]+)|domain_id_ = ([0-9]+)|\"--domain\", \"([0-9]+)\"")
set(domains)
set(bad)
set(count 0)
foreach(file ${files})
  file(READ "${file}" text)
  string(REGEX MATCHALL "${pattern}" uses "${text}")
  file(RELATIVE_PATH rel "${SOURCE_DIR}" "${file}")
  foreach(use ${uses})
    string(REGEX MATCH "[0-9]+" domain "${use}")
    math(EXPR count "${count} + 1")
    if(DEFINED where_${domain})
      list(APPEND bad "domain ${domain}: ${where_${domain}} / ${rel}: ${use}")
    else()
      set(where_${domain} "${rel}: ${use}")
    endif()
  endforeach()
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "CheckTestDomains.cmake: no domain named under ${SOURCE_DIR}/tests: "
                      "the patterns no longer match the tests")
endif()
if(bad)
  list(JOIN bad "\n  " lines)
  message(FATAL_ERROR "DDS domains named by more than one test (give each its own):\n  ${lines}")
endif()
message(STATUS "${count} DDS domains named by the tests, each once")
