# cmake -P script behind the install_and_consume test (arguments: see c_tests/CMakeLists.txt).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

foreach(f include/boximprint.h ${LIBDIR}/libboximprint.so ${LIBDIR}/${SONAME}
          ${LIBDIR}/libboximprint.so.${VERSION} ${LIBDIR}/libboximprint.a
          ${LIBDIR}/cmake/boximprint/boximprintConfig.cmake
          ${LIBDIR}/cmake/boximprint/boximprintConfigVersion.cmake
          ${LIBDIR}/pkgconfig/boximprint.pc)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()

# find_package(boximprint): the consumer project builds one program per library kind.
run(${CMAKE_COMMAND} -S "${CONSUMER_DIR}" -B "${WORK_DIR}/build"
    "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_C_COMPILER=${C_COMPILER}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${WORK_DIR}/build/consumer_shared")
message(STATUS "consumer_shared: ${run_output}")
run("${WORK_DIR}/build/consumer_static")
message(STATUS "consumer_static: ${run_output}")

# pkg-config: the flags it gives compile and link the same program.
if(NOT PKG_CONFIG)
  message(FATAL_ERROR "pkg-config not found; it is needed to test boximprint.pc")
endif()
set(ENV{PKG_CONFIG_PATH} "${prefix}/${LIBDIR}/pkgconfig")
run(${PKG_CONFIG} --cflags --libs boximprint)
string(STRIP "${run_output}" flags)
message(STATUS "pkg-config --cflags --libs boximprint: ${flags}")
separate_arguments(flag_list UNIX_COMMAND "${flags}")
set(include_ok FALSE)
foreach(f IN LISTS flag_list)
  if(f MATCHES "^-I(.*)$")
    file(REAL_PATH "${CMAKE_MATCH_1}" dir)
    file(REAL_PATH "${prefix}/include" want)
    if(dir STREQUAL want)
      set(include_ok TRUE)
    endif()
  endif()
endforeach()
if(NOT include_ok OR NOT flags MATCHES "-lboximprint")
  message(FATAL_ERROR "pkg-config flags do not point at ${prefix}: ${flags}")
endif()
run(${C_COMPILER} -std=c99 -Wall -Wextra -Werror -pedantic "${CONSUMER_DIR}/main.c"
    ${flag_list} -o "${WORK_DIR}/consumer_pkgconfig")
set(ENV{LD_LIBRARY_PATH} "${prefix}/${LIBDIR}")
run("${WORK_DIR}/consumer_pkgconfig")
message(STATUS "consumer_pkgconfig: ${run_output}")
