# Python tests of tools/ (VTK peer renderer, EXR writer), with Debian's
# /usr/bin/python3 (python3-vtk9). Rendering tests skip visibly without VTK
# or Xvfb; the EXR test reads the writer's files back with vkvr when built.
add_test(NAME tools.vtk_render
         COMMAND /usr/bin/python3 -m unittest -v test_tet_split test_vtk_render
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(tools.vtk_render PROPERTIES
  LABELS unit_tools  # the unit_<area> convention of tests/CMakeLists.txt
  TIMEOUT 300
  ENVIRONMENT "VKVR_CLI=$<TARGET_FILE:vkvr>;PYTHONDONTWRITEBYTECODE=1")
