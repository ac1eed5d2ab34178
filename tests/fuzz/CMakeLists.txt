# libFuzzer targets (SDRE_FUZZ=ON with clang++; the `fuzz` preset of CMakePresets.json, `make
# fuzz`). The libraries are built with -fsanitize=fuzzer-no-link,address,undefined (top level);
# the targets link libFuzzer's main. Their bodies are in fuzz_inputs.hpp, shared with the corpus
# regression test fuzz_corpus_test.cpp of the normal suite.
# Only the readers (with the core and solvers they call) are fuzzed: build just those, not the
# whole of experiments/ and analysis/.
add_library(sdre_fuzz_readers STATIC
  ${CMAKE_SOURCE_DIR}/experiments/arm_file.cpp ${CMAKE_SOURCE_DIR}/experiments/experiment_file.cpp
  ${CMAKE_SOURCE_DIR}/experiments/care_problem.cpp ${CMAKE_SOURCE_DIR}/experiments/json_io.cpp
  ${CMAKE_SOURCE_DIR}/experiments/yaml_reader.cpp)
target_link_libraries(sdre_fuzz_readers PUBLIC sdre_core LibYAML::LibYAML nlohmann_json::nlohmann_json
                                        PRIVATE sdre_warnings)
add_custom_target(sdre_fuzz_targets)
foreach(name arm_file_fuzz experiment_file_fuzz care_problem_fuzz)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE sdre_fuzz_readers sdre_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE SDRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(sdre_fuzz_targets ${name})
endforeach()
