# IK benchmarks: Gifu table (refined, table only, iterative DLS), UR5 closed
# form, iiwa numerical IK, and KDL's ChainIkSolverPos_LMA on the same targets.
find_package(orocos_kdl CONFIG REQUIRED)
skillsynth_add_benchmark(kinematics_bench SOURCES kinematics_bench.cpp
  LIBS skillsynth_host_kinematics ${orocos_kdl_LIBRARIES})
target_include_directories(kinematics_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
