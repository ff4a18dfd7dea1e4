# libFuzzer targets, one per input parser (scripts/fuzz builds and runs them). The libraries are
# instrumented by the top level (-fsanitize=fuzzer-no-link); only these link libFuzzer's main.
set(jointly_fuzz_targets robot profile gains scenario run_config checkpoint task study_config episode)
add_library(jointly_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(jointly_fuzz_support PUBLIC jointly_robots)
add_custom_target(fuzz_targets)
foreach(target IN LISTS jointly_fuzz_targets)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE jointly_fuzz_support jointly_runs)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets fuzz_${target})
endforeach()
target_compile_definitions(fuzz_run_config PRIVATE JOINTLY_FUZZ_SCENARIOS="${PROJECT_SOURCE_DIR}/runs/configs/scenarios")
target_compile_definitions(fuzz_study_config PRIVATE JOINTLY_FUZZ_CONFIGS="${PROJECT_SOURCE_DIR}/runs/configs")
