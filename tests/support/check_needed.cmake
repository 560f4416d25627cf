# Fails if any of PROGRAMS (a list of linked programs) depends on a shared library whose name
# contains one of FORBIDDEN (e.g. mujoco;OSMesa), according to the program's dynamic section
# (readelf -d: the NEEDED entries). s4c's own libraries are static, so what a program links of
# theirs shows up as their shared dependencies.
#   cmake -DREADELF=readelf -DPROGRAMS=a;b -DFORBIDDEN=mujoco;OSMesa -P check_needed.cmake
if(NOT READELF)
  set(READELF readelf)
endif()
foreach(program ${PROGRAMS})
  execute_process(COMMAND ${READELF} -d ${program} OUTPUT_VARIABLE dynamic RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${READELF} -d ${program} failed (${rc})")
  endif()
  string(REGEX MATCHALL "Shared library: \\[[^]]*\\]" needed "${dynamic}")
  list(TRANSFORM needed REPLACE "Shared library: \\[([^]]*)\\]" "\\1")
  foreach(lib ${needed})
    foreach(bad ${FORBIDDEN})
      if(lib MATCHES "^lib${bad}[^/]*\\.so")
        message(FATAL_ERROR "${program} links ${lib}, which it must not (forbidden: ${FORBIDDEN})")
      endif()
    endforeach()
  endforeach()
  message(STATUS "${program}: ${needed}")
endforeach()
