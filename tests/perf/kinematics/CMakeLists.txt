# IK benchmarks: Gifu table (refined, table only, iterative DLS), UR5 closed
# form, iiwa numerical IK, and KDL's ChainIkSolverPos_LMA on the same targets.
find_package(orocos_kdl CONFIG REQUIRED)
skillsynth_add_benchmark(kinematics_bench SOURCES kinematics_bench.cpp
  LIBS skillsynth_host_kinematics ${orocos_kdl_LIBRARIES})
target_include_directories(kinematics_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})

# Fixed-work driver of the UR closed form for callgrind instruction counts
# (repeatable on a loaded machine; see the comment at its top). Not a test.
add_executable(ur_ik_calls ur_ik_calls.cpp)
target_link_libraries(ur_ik_calls PRIVATE skillsynth_host_kinematics)
skillsynth_target(ur_ik_calls)
