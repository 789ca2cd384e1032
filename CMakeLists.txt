cmake_minimum_required(VERSION 3.25)
project(vkvr VERSION 0.1.0 LANGUAGES CXX C)

# Release by default: the exact integrator and the harness are numerically heavy.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries can go into a Python extension module (python/), which links
# this build's own (build/vkvr-targets.cmake) in the test fixture.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(VKVR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VKVR_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(VKVR_BUILD_TESTS "Build the GoogleTest unit and regression tests" ON)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/vkvr_dependencies.cmake)
find_package(CLI11 REQUIRED)
find_program(GLSLANG_VALIDATOR NAMES glslangValidator glslang REQUIRED)

# Warnings apply to the project's own targets only (not to third-party headers,
# which are included as SYSTEM by their imported targets).
add_library(vkvr_warnings INTERFACE)
target_compile_options(vkvr_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(VKVR_SANITIZE)
  # Line tables are all a sanitizer report's stack needs, and compile in about
  # two thirds of full debug info's time (the CI builds this configuration).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      $<$<CXX_COMPILER_ID:Clang>:-gline-tables-only>)
  add_link_options(-fsanitize=address,undefined)
  # Statistical tests run fewer seeded trials here: the sanitizers check the
  # code paths, the Release suite checks the statistics.
  add_compile_definitions(VKVR_SANITIZED=1)
endif()

if(VKVR_FUZZ)
  # Coverage instrumentation for all project code, so libFuzzer sees inside the readers.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(shaders)
add_subdirectory(renderer)
add_subdirectory(harness)
export(TARGETS vkvr_harness vkvr_renderer vkvr_shaders vkvr_warnings FILE ${CMAKE_BINARY_DIR}/vkvr-targets.cmake)

if(VKVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VKVR_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
