# The Python package (python/), tested as users install it: the fixture
# python.install pip-installs it (scikit-build-core, Debian's pybind11) with
# the pinned test tools into a venv under this build folder, all offline from
# the wheels scripts/setup.sh downloaded; vkvr._core links this build's
# libraries (python/CMakeLists.txt, VKVR_BUILD_DIR) rather than compiling the
# same sources a second time; then each test_*.py runs under
# pytest on that installed package, the report's browser test among them
# (Debian's Chromium, driven by Playwright).
set(VKVR_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH
    "the Python the package is built for and tested with (Debian's, with python3-numpy)")
set(VKVR_PYTHON_WHEELS ${CMAKE_SOURCE_DIR}/.python-wheels CACHE PATH
    "the pinned wheels scripts/setup.sh downloads (python/requirements-test.txt)")
set(venv ${CMAKE_CURRENT_BINARY_DIR}/venv)

add_test(NAME python.install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_package.sh ${VKVR_SYSTEM_PYTHON} ${venv}
                 ${VKVR_PYTHON_WHEELS} ${CMAKE_SOURCE_DIR}/python ${CMAKE_CURRENT_BINARY_DIR}/skbuild
                 ${CMAKE_BINARY_DIR} "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(python.install PROPERTIES FIXTURES_SETUP vkvr_python LABELS python TIMEOUT 2400)

file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${tests})
  get_filename_component(name ${test} NAME_WE)
  # Run from the build folder, so nothing of python/ can shadow the installed package.
  add_test(NAME python.${name}
           COMMAND ${venv}/bin/python -m pytest -q -p no:cacheprovider --rootdir ${CMAKE_CURRENT_SOURCE_DIR} ${test}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${name} PROPERTIES
    FIXTURES_REQUIRED vkvr_python LABELS python TIMEOUT 600
    ENVIRONMENT "VKVR_SOURCE_DIR=${CMAKE_SOURCE_DIR};VKVR_CLI=$<TARGET_FILE:vkvr>;VKVR_HARNESS_CLI=$<TARGET_FILE:harness>;VKVR_SCREENSHOT_DIR=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
