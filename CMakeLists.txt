cmake_minimum_required(VERSION 3.25)
project(skillsynth VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# ccache, when installed, makes repeated and parallel-worktree builds cheap; the
# cache lives outside the tree (CCACHE_DIR, default ~/.cache/ccache). The paths
# are hashed relative to this tree (base_dir, and not the build directory
# itself, hash_dir off): otherwise the absolute paths on every command line
# and in the debug information make two clones of the tree miss each other's
# objects, and CI builds a fresh clone every time. The cost: an object
# shared from another clone names that clone's build directory as its
# DW_AT_comp_dir.
find_program(SKILLSYNTH_CCACHE ccache)
if(SKILLSYNTH_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(_ccache ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1
              ${SKILLSYNTH_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${_ccache})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${_ccache})
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SKILLSYNTH_WERROR "Treat warnings as errors (CI builds)" OFF)
option(SKILLSYNTH_BUILD_TESTS "Build the tests" ON)
option(SKILLSYNTH_BUILD_PERF "Build the Google Benchmark programs in tests/perf" ON)
option(SKILLSYNTH_BUILD_HOST "Build the host tools (host/); OFF: the RT side only (cross-arm64)" ON)
# comedilib for the DAQ backend; OFF where libcomedi0 cannot be installed (the
# arm64 cross build on Debian 12: libcomedi0 is not Multi-Arch: same, so
# libcomedi0:arm64 would remove the amd64 one): --hal daq then refuses to start.
option(SKILLSYNTH_WITH_COMEDI "Build the comedi DAQ backend against comedilib" ON)
# MuJoCo for the physics bench (hal/mujoco, skillsynth-rt --hal mujoco); OFF in
# the arm64 cross build: its CMake package needs the arm64 OpenGL -dev stack.
option(SKILLSYNTH_WITH_MUJOCO "Build the MuJoCo physics bench (hal/mujoco)" ON)
set(SKILLSYNTH_SANITIZE "" CACHE STRING "Sanitizers: '', 'address;undefined' or 'thread'")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SkillsynthWarnings)
include(SkillsynthFuzz)
include(SkillsynthTesting)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# yaml-cpp: its arm64 -dev package conflicts with the amd64 one (not
# Multi-Arch: same); a cross build takes the arch-independent headers of the
# amd64 -dev and the arm64 runtime library (SkillsynthYamlCpp.cmake).
find_package(yaml-cpp QUIET)
if(NOT TARGET yaml-cpp)
  include(SkillsynthYamlCpp)
endif()
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CycloneDDS REQUIRED)
# The physics bench (hal/mujoco): libmujoco-dev 2.2.2, installed by scripts/setup.
if(SKILLSYNTH_WITH_MUJOCO)
  find_package(mujoco 2.2 REQUIRED)
endif()

if(SKILLSYNTH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(proto)
add_subdirectory(hal)
add_subdirectory(drivers)
add_subdirectory(rt)
if(SKILLSYNTH_BUILD_HOST)
  add_subdirectory(host)
endif()
if(SKILLSYNTH_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# The Debian packages skillsynth-rt and skillsynth (cpack; toolchain/deploy/README.md).
include(SkillsynthPackaging)
