# cmake -DBUILD=<build dir> -DWORK=<scratch> -DGUI=0|1 -P install_test.cmake: `cmake --install` into a fresh prefix,
# then the installed programs run from a folder outside the source and build trees: `scr --help`, `scr synth`
# of a tiny scene (the PNG writer), `scr scene info` reading it back, and with the GUI `scr-studio
# --print-options` (no window).
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/elsewhere")
set(prefix "${WORK}/prefix")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD}" --prefix "${prefix}" RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}):\n${out}")
endif()
foreach(f bin/scr share/doc/scr-studio/LICENSE share/doc/scr-studio/README.md share/doc/scr-studio/docs/architecture.md)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${prefix}/${f}\n${out}")
  endif()
endforeach()

# run(NAME EXPECTED COMMAND...): runs in ${WORK}/elsewhere; fails unless it exits 0 and prints EXPECTED.
function(run name expected)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY "${WORK}/elsewhere" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  string(FIND "${out}" "${expected}" at)
  if(NOT rc EQUAL 0 OR at EQUAL -1)
    message(FATAL_ERROR "installed ${name}: exit ${rc}, expected '${expected}' in its output:\n${out}\n${err}")
  endif()
  message(STATUS "installed ${name}: ok")
endfunction()

set(ENV{XDG_CACHE_HOME} "${WORK}/cache")
run("scr --help" "bench data" "${prefix}/bin/scr" --help)
run("scr synth" "" "${prefix}/bin/scr" synth --preset room --seed 3 --out "${WORK}/elsewhere/room" --resolution 80x60
    --train-sequences 1 --train-frames 2 --test-sequences 1 --test-frames 1 --threads 1)
run("scr scene info" "80x60" "${prefix}/bin/scr" scene info "${WORK}/elsewhere/room")
if(GUI)
  if(NOT EXISTS "${prefix}/bin/scr-studio")
    message(FATAL_ERROR "not installed: ${prefix}/bin/scr-studio")
  endif()
  run("scr-studio --print-options" "\"device\"" "${prefix}/bin/scr-studio" --print-options)
endif()
file(REMOVE_RECURSE "${WORK}")
