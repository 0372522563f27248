# rtvm: tests inside a virtual machine running Debian's PREEMPT_RT kernel
# (toolchain/rtvm). rtvm.image builds the kernel + initramfs (a ctest fixture,
# downloaded once into ~/.cache/skillsynth/rtvm); every other test boots the VM
# once and runs one group script (<group>.sh here) inside.
#
# Hook for other areas' tests: a test executable registered with
#   set_property(GLOBAL APPEND PROPERTY SKILLSYNTH_RTVM_TESTS <target>)
# is copied into the image and run inside by rtvm.registered (vcan0/vcan1 up,
# /dev/comedi0 configured as comedi_test); files it reads at run time are
# registered with set_property(GLOBAL APPEND PROPERTY SKILLSYNTH_RTVM_FILES <abs path>).
# See toolchain/rtvm/README.md.

# Not under sanitizers: their shadow memory and mlockall(MCL_FUTURE) do not
# fit the VM's 1 GB, and the sanitized runs belong to the host labels.
if(SKILLSYNTH_SANITIZE)
  return()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(RTVM_COMEDILIB REQUIRED IMPORTED_TARGET comedilib)
add_executable(rtvm_comedi_probe comedi_probe.c)
target_link_libraries(rtvm_comedi_probe PRIVATE PkgConfig::RTVM_COMEDILIB)
skillsynth_target(rtvm_comedi_probe)

# The manifest names the binaries by generator expression (their build paths
# move with the rt/ layout); written at the end of configuration, so targets
# registered anywhere in the tree are seen.
function(skillsynth_rtvm_finish)
  set(_image ${PROJECT_BINARY_DIR}/rtvm)
  set(_tools ${PROJECT_SOURCE_DIR}/toolchain/rtvm)
  set(_groups ${PROJECT_SOURCE_DIR}/tests/rtvm)
  set(_manifest "# written by tests/rtvm/CMakeLists.txt\nsource ${PROJECT_SOURCE_DIR}\n")
  foreach(_bin skillsynth-rt skillsynth skillsynth-drive-sim rtvm_comedi_probe rt_zero_alloc_test)
    if(TARGET ${_bin})
      string(APPEND _manifest "bin $<TARGET_FILE:${_bin}>\n")
    endif()
  endforeach()
  get_property(_tests GLOBAL PROPERTY SKILLSYNTH_RTVM_TESTS)
  list(REMOVE_DUPLICATES _tests)
  foreach(_t IN LISTS _tests)
    if(NOT TARGET ${_t})
      message(FATAL_ERROR "SKILLSYNTH_RTVM_TESTS names ${_t}, which is no target")
    endif()
    string(APPEND _manifest "test $<TARGET_FILE:${_t}>\n")
  endforeach()
  get_property(_files GLOBAL PROPERTY SKILLSYNTH_RTVM_FILES)
  foreach(_f IN LISTS _files)
    string(APPEND _manifest "file ${_f}\n")
  endforeach()
  file(GENERATE OUTPUT ${_image}/manifest.txt CONTENT "${_manifest}")

  add_test(NAME rtvm.image
           COMMAND ${_tools}/build-image --manifest ${_image}/manifest.txt --out ${_image})
  # First run: 71 MB download and depmod; later runs take seconds.
  set_tests_properties(rtvm.image PROPERTIES LABELS rtvm FIXTURES_SETUP rtvm_image TIMEOUT 900)

  set(_groups_list rt_setup socketcan can_controller comedi dds latency)
  if(_tests)
    list(APPEND _groups_list registered)
  endif()
  foreach(_g IN LISTS _groups_list)
    add_test(NAME rtvm.${_g}
             COMMAND ${_tools}/run --image ${_image} --timeout 400 --artefacts
                     ${_image}/artefacts/${_g} ${_groups}/${_g}.sh)
    # PROCESSORS 2: the VM has two virtual CPUs (TCG threads), so ctest -j2
    # runs it alone; one VM at a time also keeps the latency run honest.
    set_tests_properties(rtvm.${_g} PROPERTIES LABELS rtvm FIXTURES_REQUIRED rtvm_image
                                               PROCESSORS 2 TIMEOUT 450)
  endforeach()
  set_tests_properties(rtvm.latency PROPERTIES FIXTURES_SETUP rtvm_latency)
  # The in-VM histograms, compared on the host (summary.txt, latency-compare.png).
  add_test(NAME rtvm.latency_report
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/latency-compare --from ${_image}/artefacts/latency
                   --out ${_image}/artefacts/latency)
  set_tests_properties(rtvm.latency_report PROPERTIES LABELS rtvm FIXTURES_REQUIRED rtvm_latency
                                                      TIMEOUT 60)
  add_custom_target(rtvm-image
    COMMAND ${_tools}/build-image --manifest ${_image}/manifest.txt --out ${_image}
    COMMENT "RT virtual machine image in ${_image}" USES_TERMINAL)
  foreach(_dep skillsynth-rt skillsynth skillsynth-drive-sim rtvm_comedi_probe rt_zero_alloc_test ${_tests})
    if(TARGET ${_dep})
      add_dependencies(rtvm-image ${_dep})
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL skillsynth_rtvm_finish)

# Subfolders with their own CMakeLists (none yet).
file(GLOB _areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${_areas})
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
