# skillsynth_proto: the DDS types, generated from proto/idl/*.idl by Cyclone
# DDS's idlc at build time and compiled as C, plus the shared topic names and
# QoS (topics.h). The RT comms thread and the host tools both link it: it is
# the only code the two sides share.

# idlc: the CycloneDDS package exports CycloneDDS::idlc when it was built with
# the compiler; Debian ships it separately in cyclonedds-tools.
if(TARGET CycloneDDS::idlc AND NOT CMAKE_CROSSCOMPILING)
  set(SKILLSYNTH_IDLC CycloneDDS::idlc)
else()
  find_program(SKILLSYNTH_IDLC idlc NO_CMAKE_FIND_ROOT_PATH)
  if(NOT SKILLSYNTH_IDLC)
    message(FATAL_ERROR "idlc not found: install the Debian package cyclonedds-tools (scripts/setup)")
  endif()
endif()

set(_idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/skillsynth/proto)
set(_idls Common JointSetpoint JointState ControllerStatus ControllerCommand TeleopStatus)
set(_generated)
foreach(name ${_idls})
  set(_out ${_gen_dir}/${name}.c ${_gen_dir}/${name}.h)
  add_custom_command(
    OUTPUT ${_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
    COMMAND ${SKILLSYNTH_IDLC} -I ${_idl_dir} -o ${_gen_dir} ${_idl_dir}/${name}.idl
    DEPENDS ${_idl_dir}/${name}.idl ${_idl_dir}/Common.idl
    COMMENT "idlc ${name}.idl"
    VERBATIM)
  list(APPEND _generated ${_out})
endforeach()

add_library(skillsynth_proto STATIC ${_generated} src/topics.c)
set_target_properties(skillsynth_proto PROPERTIES LINKER_LANGUAGE C)
target_include_directories(skillsynth_proto PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(skillsynth_proto PUBLIC CycloneDDS::ddsc)
skillsynth_target(skillsynth_proto)
add_subdirectory(security)
