# Benchmarks are programs that print figures (bench/README.md); none is a test.
find_package(benchmark REQUIRED)

add_executable(demcrete_micro micro_benchmarks.cpp)
target_link_libraries(demcrete_micro PRIVATE demcrete_lib benchmark::benchmark)

add_executable(demcrete_triad triad.cpp)
target_link_libraries(demcrete_triad PRIVATE OpenMP::OpenMP_CXX)
