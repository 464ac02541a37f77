# C tests: strict C99 programs (one per C type), the header compiled alone as C99 and as
# C++, the install-and-consume test, and memcheck runs when valgrind is found.
set(BXI_C_FLAGS -Wall -Wextra -Werror -pedantic)
set(BXI_C_TESTS test_version_status test_last_error test_face test_options test_mesh
                 test_quality test_imprint test_surface test_surface_metric test_batch readme_example)

foreach(t IN LISTS BXI_C_TESTS ITEMS header_c99)
  add_executable(${t} ${t}.c)
  set_target_properties(${t} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${t} PRIVATE ${BXI_C_FLAGS})
  target_link_libraries(${t} PRIVATE boximprint::boximprint m)
  add_test(NAME ${t} COMMAND ${t})
endforeach()

add_executable(header_cxx header_cxx.cpp)
set_target_properties(header_cxx PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON
                                            CXX_EXTENSIONS OFF)
target_compile_options(header_cxx PRIVATE ${BXI_C_FLAGS})
target_link_libraries(header_cxx PRIVATE boximprint::boximprint)
add_test(NAME header_cxx COMMAND header_cxx)

# Reliability (issue 8): the C side of the bad-input catalogue and the thread test, in a
# list of their own so edits of the main list do not collide with them.
find_package(Threads REQUIRED)
set(BXI_C_TESTS_RELIABILITY test_bad_input test_threads)
foreach(t IN LISTS BXI_C_TESTS_RELIABILITY)
  add_executable(${t} ${t}.c)
  set_target_properties(${t} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${t} PRIVATE ${BXI_C_FLAGS})
  target_link_libraries(${t} PRIVATE boximprint::boximprint m Threads::Threads)
  add_test(NAME ${t} COMMAND ${t})
endforeach()

find_program(VALGRIND valgrind)
if(VALGRIND)
  foreach(t IN LISTS BXI_C_TESTS ITEMS header_cxx)
    set(args "")
    if(t STREQUAL "test_face")
      set(args --skip-slow) # a million add_hole calls take minutes under memcheck
    endif()
    add_test(NAME memcheck_${t}
             COMMAND ${VALGRIND} --tool=memcheck --leak-check=full --error-exitcode=1
                     --suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp
                     --quiet $<TARGET_FILE:${t}> ${args})
  endforeach()
else()
  message(STATUS "valgrind not found: the memcheck tests are not registered")
endif()
if(VALGRIND)
  foreach(t IN LISTS BXI_C_TESTS_RELIABILITY)
    add_test(NAME memcheck_${t}
             COMMAND ${VALGRIND} --tool=memcheck --leak-check=full --error-exitcode=1
                     --quiet $<TARGET_FILE:${t}> --quick)
  endforeach()
endif()

# Installs this build into a scratch prefix, then builds and runs c_tests/consumer against
# it through find_package (shared and static) and through pkg-config.
find_program(PKG_CONFIG pkg-config)
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consume
                 -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DSONAME=${BXI_SONAME}
                 -DVERSION=${PROJECT_VERSION}
                 -DC_COMPILER=${CMAKE_C_COMPILER}
                 -DPKG_CONFIG=${PKG_CONFIG}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
