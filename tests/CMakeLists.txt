# Unit tests mirror the source tree: renderer/<area>/x.cpp <-> tests/<area>/x_test.cpp.
# Every tests/<area>/*_test.cpp is its own GoogleTest executable (so one area's
# build break does not stop another's tests); gtest_discover_tests registers
# each case with ctest, labelled "unit_<area>" (one label: gtest_discover_tests
# cannot pass a list; `ctest -L unit` matches every area, `-L unit_mesh` one). An area may add a
# CMakeLists.txt of its own for anything else (regression tests, CLI tests).
find_package(GTest REQUIRED)
include(GoogleTest)

# Real data sets (../shared/data beside the checkout); tests that need them
# skip visibly (GTEST_SKIP) when absent.
get_filename_component(VKVR_SHARED_DATA ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
set(VKVR_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
# The Python that runs the reader tests' writers (tests/mesh/writers: pynrrd,
# nibabel, VTK), made by scripts/setup.sh. Tests that need it fail (not skip)
# without it, naming scripts/setup.sh.
set(VKVR_TEST_PYTHON ${CMAKE_SOURCE_DIR}/.venv/bin/python3 CACHE FILEPATH
    "python of the test venv (scripts/setup.sh) with pynrrd, nibabel and VTK")

# Build time (CI runs two full builds; test code is most of it): every test
# parses the same system headers, so they share one precompiled header, and
# test code is compiled at -O1 (the libraries under test keep the build type's
# optimisation). The first test made owns the header; the others reuse it.
set(vkvr_test_pch_headers
    <gtest/gtest.h> <nlohmann/json.hpp> <opencv2/core.hpp> <glm/glm.hpp>
    <algorithm> <cmath> <cstdio> <cstring> <filesystem> <fstream> <functional>
    <limits> <map> <random> <set> <sstream> <string> <vector>)

function(vkvr_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE -O1)
  get_property(pch_owner GLOBAL PROPERTY vkvr_test_pch_owner)
  if(pch_owner)
    target_precompile_headers(${name} REUSE_FROM ${pch_owner})
  else()
    target_precompile_headers(${name} PRIVATE ${vkvr_test_pch_headers})
    set_property(GLOBAL PROPERTY vkvr_test_pch_owner ${name})
  endif()
  target_link_libraries(${name} PRIVATE ${T_LIBS} vkvr_harness vkvr_renderer vkvr_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    VKVR_SHARED_DATA="${VKVR_SHARED_DATA}" VKVR_TEST_DATA="${VKVR_TEST_DATA}"
    VKVR_SOURCE_DIR="${CMAKE_SOURCE_DIR}" VKVR_BINARY_DIR="${CMAKE_BINARY_DIR}"
    VKVR_TEST_PYTHON="${VKVR_TEST_PYTHON}"
    VKVR_CLI="$<TARGET_FILE:vkvr>" $<$<TARGET_EXISTS:harness>:VKVR_HARNESS_CLI="$<TARGET_FILE:harness>">)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

foreach(area util spec mesh image camera transfer optics exact vk render harness cli tools reliability python)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  foreach(src ${sources})
    get_filename_component(name ${src} NAME_WE)
    vkvr_add_test(${name} SOURCES ${src} LABELS unit_${area})
  endforeach()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regression/CMakeLists.txt)
  add_subdirectory(regression)
endif()
