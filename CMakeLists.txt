cmake_minimum_required(VERSION 3.20)
project(demcrete VERSION 0.1.0 LANGUAGES C CXX)  # C: only for FindHDF5's probe

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEMCRETE_NATIVE "Optimise for this CPU (-march=native); off by default since CI machines differ" OFF)
option(DEMCRETE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(DEMCRETE_TESTS "Build the test suite" ON)
option(DEMCRETE_BENCH "Build the benchmarks" ON)
option(DEMCRETE_FUZZ "Build only the libFuzzer harnesses of the input readers (clang++; tools/fuzz.sh)" OFF)
option(DEMCRETE_MPI "Run one simulation on several MPI ranks (docs/parallel.md), when MPI is installed" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
if(DEMCRETE_MPI AND NOT DEMCRETE_FUZZ)
  # Debian's libopenmpi-dev; without it the build is the one-rank program.
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "MPI not found: demcrete runs on one rank")
  endif()
endif()
set(DEMCRETE_WITH_MPI FALSE)
if(DEMCRETE_MPI AND MPI_CXX_FOUND)
  set(DEMCRETE_WITH_MPI TRUE)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-add contraction: a*b + c is rounded twice on every
# processor, so the AVX2/AVX-512 variants of the link kernel compute the same
# bits as the baseline one. (A DEMCRETE_NATIVE build does not: Eigen's vector
# width follows the instruction set, docs/performance.md.)
add_compile_options(-ffp-contract=off)
# errno is never read after a math call and no floating-point trap is ever
# enabled: without these the vectoriser may not turn a square root or a
# division under a select into SIMD code. Neither changes a computed value.
add_compile_options(-fno-math-errno -fno-trapping-math)
if(DEMCRETE_NATIVE)
  # One instruction set, this CPU's: no per-ISA clones of the kernels
  # (src/core/target_clones.hpp), whose helpers could not be inlined into them.
  add_compile_options(-march=native)
  add_compile_definitions(DEMCRETE_NATIVE_BUILD)
endif()
if(DEMCRETE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(DEMCRETE_FUZZ)
  # The readers alone, instrumented for libFuzzer (tests/fuzz/): nothing else is built.
  add_subdirectory(tests/fuzz)
  return()
endif()

# The Python module (python/, docs/python.md): on when pybind11 is found. Not
# with the sanitizers, whose runtime a plain python3 does not load.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's python3-pybind11 and python3-numpy belong to the system interpreter;
  # a python3 earlier on PATH (pyenv, a venv) may lack them.
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND NOT DEMCRETE_SANITIZE)
  set(DEMCRETE_PYTHON_DEFAULT ON)
else()
  set(DEMCRETE_PYTHON_DEFAULT OFF)
endif()
option(DEMCRETE_PYTHON "Build the Python module demcrete (pybind11) into build/python" ${DEMCRETE_PYTHON_DEFAULT})
if(DEMCRETE_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR "DEMCRETE_PYTHON is ON but pybind11 was not found (Debian: pybind11-dev python3-pybind11)")
elseif(DEMCRETE_PYTHON)
  message(STATUS "demcrete: the Python module is built (pybind11 ${pybind11_VERSION}, ${Python_EXECUTABLE})")
elseif(NOT pybind11_FOUND)
  message(STATUS "demcrete: no Python module (pybind11 not found; Debian: pybind11-dev python3-pybind11)")
else()
  message(STATUS "demcrete: no Python module (DEMCRETE_PYTHON is OFF)")
endif()

add_subdirectory(src)
add_subdirectory(app)
if(DEMCRETE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEMCRETE_PYTHON)
  add_subdirectory(python)  # after enable_testing: it adds the pytest files as tests
endif()
if(DEMCRETE_BENCH)
  add_subdirectory(bench)
endif()
