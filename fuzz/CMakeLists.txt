# libFuzzer targets (clang only; configure with -DVKVR_FUZZ=ON, usually together
# with -DVKVR_SANITIZE=ON). Each target gets a ctest entry labelled "fuzz" that
# runs it for VKVR_FUZZ_SECONDS on a corpus seeded from tests/data (the lattice
# readers' from tests/data/lattice) and the real data (fuzz/seeds/small.exr: an 8 x 8 `vkvr render` output with its header
# attributes); a crash fails the test and leaves the input in build/fuzz/artifacts/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VKVR_FUZZ needs clang (CC=clang CXX=clang++)")
endif()
set(VKVR_FUZZ_SECONDS 60 CACHE STRING "seconds per fuzz target in the ctest run")

set(seeds_mesh ${CMAKE_SOURCE_DIR}/tests/data/mesh)
set(shared ${CMAKE_SOURCE_DIR}/../shared/data)

function(vkvr_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;DEFINES;SEEDS" ${ARGN})
  # The inputs of past crashes (tests/data/regressions/<name without fuzz_>_*) seed their target too.
  string(REGEX REPLACE "^fuzz_" "" reader ${name})
  list(APPEND F_SEEDS "${CMAKE_SOURCE_DIR}/tests/data/regressions/${reader}_*")
  add_executable(${name} ${F_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE ${F_DEFINES})
  target_link_libraries(${name} PRIVATE vkvr_renderer vkvr_warnings)
  add_test(NAME fuzz.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${name}>
                   ${VKVR_FUZZ_SECONDS} ${CMAKE_CURRENT_BINARY_DIR} ${F_SEEDS})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 900)
endfunction()

vkvr_fuzz_target(fuzz_vtk_legacy SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readVtkLegacy VKVR_FUZZ_EXT="vtk"
  SEEDS "${seeds_mesh}/*.vtk" "${shared}/vtk_tetramesh_small/tetraMesh.vtk"
        "${shared}/lox_post_tets_vtk/post.vtk" "${shared}/spx/spx.vtk" "${shared}/torus_tets/torus.vtk")
vkvr_fuzz_target(fuzz_vtu SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readVtu VKVR_FUZZ_EXT="vtu"
  SEEDS "${CMAKE_SOURCE_DIR}/tests/data/vtu/*.vtu" "${seeds_mesh}/*.vtu")
set(lattice ${CMAKE_SOURCE_DIR}/tests/data/lattice)
vkvr_fuzz_target(fuzz_vti SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readVti VKVR_FUZZ_EXT="vti"
  SEEDS "${lattice}/*.vti")
vkvr_fuzz_target(fuzz_vtr SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readVtr VKVR_FUZZ_EXT="vtr"
  SEEDS "${lattice}/*.vtr")
vkvr_fuzz_target(fuzz_nrrd SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readNrrd VKVR_FUZZ_EXT="nrrd"
  SEEDS "${lattice}/*.nrrd")
vkvr_fuzz_target(fuzz_nifti SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readNifti VKVR_FUZZ_EXT="nii"
  SEEDS "${lattice}/*.nii" "${lattice}/*.nii.gz" "${shared}/nifti_stat_map/image_10426.nii.gz")
vkvr_fuzz_target(fuzz_slc SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readSlc VKVR_FUZZ_EXT="slc"
  SEEDS "${lattice}/*.slc" "${shared}/ironprot_pt_reference/neghip.slc")
vkvr_fuzz_target(fuzz_off SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readOff VKVR_FUZZ_EXT="off"
  SEEDS "${seeds_mesh}/*.off")
vkvr_fuzz_target(fuzz_ucd SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readUcd VKVR_FUZZ_EXT="inp"
  SEEDS "${seeds_mesh}/*.inp" "${shared}/spx/spx.inp")
set(p3d ${CMAKE_SOURCE_DIR}/tests/data/plot3d)
vkvr_fuzz_target(fuzz_plot3d_grid SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_PLOT3D_GRID
  SEEDS "${p3d}/*.xyz" "${shared}/bluntfin_plot3d/bluntfinxyz.bin")
vkvr_fuzz_target(fuzz_plot3d_solution SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_PLOT3D_SOLUTION="${p3d}/single_be_f64.xyz"
  SEEDS "${p3d}/single_be_f64.q")
set(surface ${CMAKE_SOURCE_DIR}/tests/data/surface)
vkvr_fuzz_target(fuzz_off_surface SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readOffSurface VKVR_FUZZ_EXT="off"
  SEEDS "${surface}/*.off")
vkvr_fuzz_target(fuzz_ply SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readPly VKVR_FUZZ_EXT="ply"
  SEEDS "${surface}/*.ply")
vkvr_fuzz_target(fuzz_obj SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readObj VKVR_FUZZ_EXT="obj"
  SEEDS "${surface}/*.obj")
vkvr_fuzz_target(fuzz_stl SOURCES fuzz_mesh_readers.cpp
  DEFINES VKVR_FUZZ_READER=readStl VKVR_FUZZ_EXT="stl"
  SEEDS "${surface}/*.stl")
vkvr_fuzz_target(fuzz_spec SOURCES fuzz_spec.cpp
  SEEDS "${CMAKE_SOURCE_DIR}/specs/*.json")
vkvr_fuzz_target(fuzz_exr SOURCES fuzz_exr.cpp
  SEEDS "${CMAKE_CURRENT_SOURCE_DIR}/seeds/*.exr")
