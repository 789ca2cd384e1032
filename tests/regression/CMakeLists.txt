# Regression thresholds (issue 7): for every (scene, setting) pair in
# tests/thresholds.json, ctest renders the image of the scene's method (pt
# unless the scene names "method", e.g. raymarch, whose settings are
# "raymarch_settings") and runs `harness compare` against the scene's
# benchmark (exact unless the scene names "benchmark") with --max gates.
# Benchmarks are rendered at test time (fixture per scene) at the scene's
# test resolution. Labelled "regression": `ctest -L regression` runs just them.
set(thresholds ${CMAKE_SOURCE_DIR}/tests/thresholds.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${thresholds})
file(READ ${thresholds} doc)
set(out ${CMAKE_CURRENT_BINARY_DIR})
set(vkvr $<TARGET_FILE:vkvr>)
set(harness $<TARGET_FILE:harness>)

string(JSON nscenes LENGTH "${doc}" scenes)
math(EXPR last "${nscenes} - 1")
foreach(i RANGE ${last})
  string(JSON scene MEMBER "${doc}" scenes ${i})
  string(JSON spec GET "${doc}" scenes ${scene} spec)
  string(JSON size GET "${doc}" scenes ${scene} size)
  string(JSON benchmark ERROR_VARIABLE none GET "${doc}" scenes ${scene} benchmark)
  if(none)
    set(benchmark exact)
  endif()
  set(spec ${CMAKE_SOURCE_DIR}/${spec})
  add_test(NAME regression.${scene}.benchmark
           COMMAND ${vkvr} render ${spec} -o ${out}/${scene}_benchmark.exr --method ${benchmark}
                   --width ${size} --height ${size})
  set_tests_properties(regression.${scene}.benchmark PROPERTIES
    FIXTURES_SETUP bench_${scene} LABELS regression)
endforeach()

string(JSON ncases LENGTH "${doc}" cases)
math(EXPR last "${ncases} - 1")
foreach(i RANGE ${last})
  string(JSON scene GET "${doc}" cases ${i} scene)
  string(JSON setting GET "${doc}" cases ${i} setting)
  string(JSON method ERROR_VARIABLE none GET "${doc}" scenes ${scene} method)
  if(none)
    set(method pt)
  endif()
  if(method STREQUAL "raymarch")
    string(JSON approx GET "${doc}" raymarch_settings ${setting})
  else()
    string(JSON approx GET "${doc}" settings ${setting})
  endif()
  string(JSON spec GET "${doc}" scenes ${scene} spec)
  string(JSON size GET "${doc}" scenes ${scene} size)
  set(spec ${CMAKE_SOURCE_DIR}/${spec})
  set(image ${out}/${scene}_${setting}.exr)
  set(approx_args "")
  if(NOT approx STREQUAL "")
    set(approx_args --approx ${approx})
  endif()
  set(gates "")
  string(JSON ngates LENGTH "${doc}" cases ${i} max)
  math(EXPR glast "${ngates} - 1")
  foreach(g RANGE ${glast})
    string(JSON key MEMBER "${doc}" cases ${i} max ${g})
    string(JSON value GET "${doc}" cases ${i} max ${key})
    list(APPEND gates --max ${key}=${value})
  endforeach()
  add_test(NAME regression.${scene}.${setting}.render
           COMMAND ${vkvr} render ${spec} -o ${image} --method ${method} ${approx_args}
                   --width ${size} --height ${size})
  set_tests_properties(regression.${scene}.${setting}.render PROPERTIES
    FIXTURES_SETUP pt_${scene}_${setting} LABELS regression)
  add_test(NAME regression.${scene}.${setting}
           COMMAND ${harness} compare ${image} ${out}/${scene}_benchmark.exr --spec ${spec}
                   --json ${out}/${scene}_${setting}.json ${gates})
  set_tests_properties(regression.${scene}.${setting} PROPERTIES
    FIXTURES_REQUIRED "bench_${scene};pt_${scene}_${setting}" LABELS regression)
endforeach()
