# Drivers: can/ (SocketCAN, CiA 402, packed frames, drive emulator) and daq/ (Comedi).
foreach(driver can daq)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${driver}/CMakeLists.txt)
    add_subdirectory(${driver})
  endif()
endforeach()
