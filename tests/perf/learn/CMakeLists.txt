# CMA-ES evaluation counts on the issue-15 table (10-D sphere, ellipsoid,
# Rosenbrock, median over seeds). A driver, not a Google Benchmark: the figure
# is a count, not a time. ctest runs it with one seed so it cannot rot.
add_executable(cma_es_table cma_es_table.cpp)
target_link_libraries(cma_es_table PRIVATE skillsynth_host_learn nlohmann_json::nlohmann_json)
skillsynth_target(cma_es_table)
add_test(NAME cma_es_table.smoke COMMAND cma_es_table --seeds 1)
set_tests_properties(cma_es_table.smoke PROPERTIES LABELS perf TIMEOUT 120)

# Time per embodiment mapping per robot on the shipped mocap run (figures by
# hand from a release build; the smoke test maps one segment per robot).
add_executable(embodiment_timing embodiment_timing.cpp)
target_link_libraries(embodiment_timing PRIVATE skillsynth_host_learn nlohmann_json::nlohmann_json)
skillsynth_target(embodiment_timing)
add_test(NAME embodiment_timing.smoke COMMAND embodiment_timing --segments 1
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(embodiment_timing.smoke PROPERTIES LABELS perf TIMEOUT 300)

# Time of one vMCI segmentation per recording (CPU and wall; figures in
# docs/learning.md come from the segment command, this is the in-process view).
add_executable(vmci_timing vmci_timing.cpp)
target_link_libraries(vmci_timing PRIVATE skillsynth_host_learn)
skillsynth_target(vmci_timing)
add_test(NAME vmci_timing.smoke COMMAND vmci_timing --repetitions 1
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(vmci_timing.smoke PROPERTIES LABELS perf TIMEOUT 120)
