# libFuzzer harnesses of the input readers (docs/reliability.md, "Fuzzing"):
# the scenario loader with --set, the particle CSV, the history CSV and the
# formula arguments, under AddressSanitizer and UndefinedBehaviorSanitizer.
# Built by tools/fuzz.sh into a folder of their own (-DDEMCRETE_FUZZ=ON, clang++).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DEMCRETE_FUZZ needs clang++ and libFuzzer (Debian: clang, libclang-rt-dev): see tools/fuzz.sh")
endif()
set(src ${PROJECT_SOURCE_DIR}/src)
set(DEMCRETE_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
# Only the sources the readers need, instrumented for coverage.
add_library(demcrete_inputs STATIC
  ${src}/io/scenario.cpp ${src}/io/scenario_schema.cpp ${src}/io/particles_csv.cpp ${src}/io/history_csv.cpp ${src}/io/input_file.cpp
  ${src}/analysis/formulae.cpp ${src}/analysis/formula_json.cpp ${src}/core/particles.cpp)
target_include_directories(demcrete_inputs PUBLIC ${src})
target_compile_options(demcrete_inputs PUBLIC ${DEMCRETE_FUZZ_FLAGS})
target_link_libraries(demcrete_inputs PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
                      tomlplusplus::tomlplusplus)
foreach(harness scenario particles_csv history_csv formula)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE demcrete_inputs)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# The formula harness drives the command itself (its option parsing included).
target_sources(fuzz_formula PRIVATE ${PROJECT_SOURCE_DIR}/app/cmd_formula.cpp)
target_include_directories(fuzz_formula PRIVATE ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(fuzz_formula PRIVATE CLI11::CLI11)
