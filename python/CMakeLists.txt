# The vkvr Python package's native module, built by scikit-build-core
# (python/pyproject.toml) with the project's own libraries: the top-level
# CMake project is added below with its tests off, and only what vkvr._core
# links is built, with position-independent code. pybind11 is Debian's
# (pybind11-dev); nothing is downloaded.
cmake_minimum_required(VERSION 3.25)
project(vkvr_python LANGUAGES CXX C)

# VKVR_BUILD_DIR: link the libraries of an existing vkvr build of the same
# sources instead of compiling them again (the ctest fixture python.install
# does, so the suite compiles the libraries once).
set(VKVR_BUILD_DIR "" CACHE PATH "a vkvr build folder whose libraries vkvr._core links")
if(VKVR_BUILD_DIR)
  if(NOT EXISTS ${VKVR_BUILD_DIR}/vkvr-targets.cmake)
    message(FATAL_ERROR "VKVR_BUILD_DIR=${VKVR_BUILD_DIR}: no vkvr-targets.cmake there (configure and build vkvr in it first)")
  endif()
  include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/vkvr_dependencies.cmake)
  include(${VKVR_BUILD_DIR}/vkvr-targets.cmake)
else()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  set(VKVR_BUILD_TESTS OFF CACHE BOOL "the Python package builds no C++ tests" FORCE)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/.. vkvr EXCLUDE_FROM_ALL)
endif()

find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core MODULE src/vkvr_python.cpp)
target_link_libraries(_core PRIVATE vkvr_harness vkvr_renderer vkvr_warnings)
target_compile_features(_core PRIVATE cxx_std_20)
install(TARGETS _core LIBRARY DESTINATION vkvr)
