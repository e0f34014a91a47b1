cmake_minimum_required(VERSION 3.25)
project(twtlkit VERSION 0.1.0 LANGUAGES CXX)

# twtlkit: certified multi-robot TWTL task allocation.
# Modules depend one way: logic -> automata -> mdp -> verify -> alloc -> fleet; cli/ sits on top.

option(TWTLKIT_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(TWTLKIT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TWTLKIT_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(TWTLKIT_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer (CI: build-asan/)" OFF)
option(TWTLKIT_BUILD_FUZZERS "Build the libFuzzer harnesses of fuzz/ (clang only; scripts/fuzz.sh: build-fuzz/)" OFF)
option(TWTLKIT_BUILD_PYTHON "Build the Python module twtlkit (pybind11) into build/python" ON)
# A sanitized interpreter would be needed to load a sanitized extension: no Python module there.
if(TWTLKIT_SANITIZE OR TWTLKIT_BUILD_FUZZERS)
  set(TWTLKIT_BUILD_PYTHON OFF)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ---- dependencies (all Debian packages; scripts/install-deps.sh installs them)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
# CGAL is header-only over GMP/MPFR; only the exact-arithmetic .cpp files include it.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)

# Clang (the fuzz build) leaves sized deallocation off by default; GCC has it on in C++14+.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-fsized-deallocation)
endif()

# ---- sanitizers: for every target, so a library bug is caught in the code that has it.
# -fno-sanitize-recover=all makes any report fatal (a test that triggers one fails).
if(TWTLKIT_SANITIZE OR TWTLKIT_BUILD_FUZZERS)
  set(twtlkit_sanitizers address,undefined)
  if(TWTLKIT_BUILD_FUZZERS)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      message(FATAL_ERROR "TWTLKIT_BUILD_FUZZERS needs clang (libFuzzer); scripts/fuzz.sh uses clang++-14")
    endif()
    set(twtlkit_sanitizers fuzzer-no-link,address,undefined)
  endif()
  add_compile_options(-fsanitize=${twtlkit_sanitizers} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# ---- common compile settings
add_library(twtlkit_warnings INTERFACE)
target_compile_options(twtlkit_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${TWTLKIT_WERROR}>:-Werror>
  # GCC 12 reports false -Wrestrict on `"literal" + std::string` at -O2/-O3 (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# twtlkit_module(NAME SOURCES ... DEPS ... PRIVATE_DEPS ...)
# One static library per module, public headers under NAME/include/twtlkit/NAME/. Every module is
# also installed and exported as twtlkit::NAME (cmake --install; see "Installing" in the README):
# a new module is the one twtlkit_module() call, nothing else. Its PRIVATE_DEPS must be found by
# cmake/twtlkitConfig.cmake.in too (a static library's consumers link them).
include(GNUInstallDirs)
function(twtlkit_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(include_dirs $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(M_SOURCES)
    add_library(twtlkit_${name} STATIC ${M_SOURCES})
    target_include_directories(twtlkit_${name} PUBLIC ${include_dirs}
                                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_compile_features(twtlkit_${name} PUBLIC cxx_std_20)
    target_link_libraries(twtlkit_${name} PUBLIC ${M_DEPS} PRIVATE twtlkit_warnings ${M_PRIVATE_DEPS})
  else()
    add_library(twtlkit_${name} INTERFACE)
    target_include_directories(twtlkit_${name} INTERFACE ${include_dirs})
    target_compile_features(twtlkit_${name} INTERFACE cxx_std_20)
    target_link_libraries(twtlkit_${name} INTERFACE ${M_DEPS})
  endif()
  add_library(twtlkit::${name} ALIAS twtlkit_${name})
  set_target_properties(twtlkit_${name} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS twtlkit_${name} EXPORT twtlkitTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(logic)
add_subdirectory(automata)
add_subdirectory(mdp)
add_subdirectory(verify)
add_subdirectory(alloc)
add_subdirectory(fleet)
add_subdirectory(cli)

# ---- installable package: the CLI, public headers, static libraries, twtlkitConfig.cmake
# (find_package(twtlkit) then link twtlkit::logic … twtlkit::alloc).
include(CMakePackageConfigHelpers)
install(TARGETS twtlkit_warnings EXPORT twtlkitTargets)  # linked privately (link-only) by the modules
install(EXPORT twtlkitTargets NAMESPACE twtlkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/twtlkit)
configure_package_config_file(cmake/twtlkitConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/twtlkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/twtlkit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/twtlkitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/twtlkitConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/twtlkitConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/twtlkit)

if(TWTLKIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# After enable_testing(): python/ registers its pytest suite with ctest.
if(TWTLKIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TWTLKIT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(TWTLKIT_BUILD_FUZZERS OR TWTLKIT_BUILD_TESTS)
  add_subdirectory(fuzz)  # the fuzzers and (tests) their replay over fuzz/regressions and fuzz/corpus
endif()
