# Builds the Rust library with cargo, exposes it as boximprint::boximprint, builds and
# registers the C tests, and installs the library, header, CMake package and pkg-config file.
#
#   cmake -S . -B build && cmake --build build && ctest --test-dir build --output-on-failure
#
# Cargo's output goes to <build>/cargo (CARGO_TARGET_DIR), so a CMake build never touches
# the crate's own target/ and every build tree is self-contained.
cmake_minimum_required(VERSION 3.22)

# Cargo.toml is the one place the version lives.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" _bxi_version_line
     REGEX "^version = \"[0-9]+\\.[0-9]+\\.[0-9]+\"" LIMIT_COUNT 1)
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" BXI_VERSION "${_bxi_version_line}")

project(boximprint VERSION ${BXI_VERSION} LANGUAGES C CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(BOXIMPRINT_STATIC "Link the C tests against the static library" OFF)
option(BOXIMPRINT_TESTS "Build and register the C tests" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CARGO cargo HINTS "$ENV{CARGO_HOME}/bin" "$ENV{HOME}/.cargo/bin" REQUIRED)

set(BXI_CARGO_TARGET_DIR "${CMAKE_BINARY_DIR}/cargo")
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(BXI_CARGO_PROFILE_FLAG "")
  set(BXI_CARGO_OUT "${BXI_CARGO_TARGET_DIR}/debug")
else()
  set(BXI_CARGO_PROFILE_FLAG "--release")
  set(BXI_CARGO_OUT "${BXI_CARGO_TARGET_DIR}/release")
endif()
set(BXI_SHARED_LIB "${BXI_CARGO_OUT}/libboximprint.so")
# The SONAME build.rs gives the library: before 1.0 every minor release may break the ABI.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(BXI_SONAME "libboximprint.so.0.${PROJECT_VERSION_MINOR}")
else()
  set(BXI_SONAME "libboximprint.so.${PROJECT_VERSION_MAJOR}")
endif()
set(BXI_STATIC_LIB "${BXI_CARGO_OUT}/libboximprint.a")

# Cargo knows what is out of date, so it runs on every build and decides itself.
add_custom_target(boximprint_cargo ALL
  COMMAND ${CMAKE_COMMAND} -E env "CARGO_TARGET_DIR=${BXI_CARGO_TARGET_DIR}"
          ${CARGO} build --lib ${BXI_CARGO_PROFILE_FLAG} --locked
  # Executables record the SONAME, so the build tree needs a file of that name too.
  COMMAND ${CMAKE_COMMAND} -E create_symlink libboximprint.so "${BXI_CARGO_OUT}/${BXI_SONAME}"
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  BYPRODUCTS "${BXI_SHARED_LIB}" "${BXI_STATIC_LIB}"
  COMMENT "cargo build --lib ${BXI_CARGO_PROFILE_FLAG}"
  USES_TERMINAL)

# What a Rust static library needs from the system on Linux (rustc --print
# native-static-libs); the installed package and boximprint.pc say the same.
set(BXI_STATIC_SYSTEM_LIBS gcc_s util rt pthread m dl c)

add_library(boximprint_shared SHARED IMPORTED GLOBAL)
set_target_properties(boximprint_shared PROPERTIES
  IMPORTED_LOCATION "${BXI_SHARED_LIB}"
  IMPORTED_SONAME "${BXI_SONAME}"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include")
add_dependencies(boximprint_shared boximprint_cargo)

add_library(boximprint_static STATIC IMPORTED GLOBAL)
set_target_properties(boximprint_static PROPERTIES
  IMPORTED_LOCATION "${BXI_STATIC_LIB}"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include"
  INTERFACE_LINK_LIBRARIES "${BXI_STATIC_SYSTEM_LIBS}")
add_dependencies(boximprint_static boximprint_cargo)

if(BOXIMPRINT_STATIC)
  add_library(boximprint::boximprint ALIAS boximprint_static)
else()
  add_library(boximprint::boximprint ALIAS boximprint_shared)
endif()

# ---- install -----------------------------------------------------------------------------
# libboximprint.so.X.Y.Z, with the SONAME link and the development link to it.
install(FILES "${BXI_SHARED_LIB}" DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        RENAME "libboximprint.so.${PROJECT_VERSION}"
        PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                    WORLD_READ WORLD_EXECUTE)
install(CODE "
  set(_bxi_dir \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}\")
  message(STATUS \"Installing: \${_bxi_dir}/${BXI_SONAME} -> libboximprint.so.${PROJECT_VERSION}\")
  file(CREATE_LINK \"libboximprint.so.${PROJECT_VERSION}\" \"\${_bxi_dir}/${BXI_SONAME}\" SYMBOLIC)
  file(CREATE_LINK \"${BXI_SONAME}\" \"\${_bxi_dir}/libboximprint.so\" SYMBOLIC)
")
install(FILES "${BXI_STATIC_LIB}" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES include/boximprint.h DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")

set(BXI_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/boximprint")
configure_package_config_file(cmake/boximprintConfig.cmake.in
  "${CMAKE_BINARY_DIR}/boximprintConfig.cmake"
  INSTALL_DESTINATION "${BXI_CMAKE_DIR}"
  PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
# 0.x releases may break the API at every minor version.
write_basic_package_version_file("${CMAKE_BINARY_DIR}/boximprintConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/boximprintConfig.cmake"
              "${CMAKE_BINARY_DIR}/boximprintConfigVersion.cmake"
        DESTINATION "${BXI_CMAKE_DIR}")

list(TRANSFORM BXI_STATIC_SYSTEM_LIBS PREPEND "-l" OUTPUT_VARIABLE _bxi_private)
list(JOIN _bxi_private " " BXI_PC_LIBS_PRIVATE)
# Relative to the .pc file, so an installed tree can be moved (or installed with --prefix).
file(RELATIVE_PATH BXI_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(cmake/boximprint.pc.in "${CMAKE_BINARY_DIR}/boximprint.pc" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/boximprint.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")

# ---- C tests -----------------------------------------------------------------------------
if(BOXIMPRINT_TESTS)
  enable_testing()
  add_subdirectory(c_tests)
endif()
