# Benchmarks are programs that print figures (bench/README.md); none is a test.
find_package(benchmark REQUIRED)

add_executable(demcrete_micro micro_benchmarks.cpp)
target_link_libraries(demcrete_micro PRIVATE demcrete_lib benchmark::benchmark)
