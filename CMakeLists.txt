cmake_minimum_required(VERSION 3.25)
project(imd VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)
# The stages' static libraries also go into the Python module, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(IMD_WERROR "Treat warnings as errors" OFF)
option(IMD_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(IMD_BUILD_BENCH "Build the benchmarks in bench/" ON)
# make fuzz: a clang build of the parsers' fuzz targets with libFuzzer, ASan and UBSan (only
# the libraries, the command line and tests/fuzz).
option(IMD_FUZZ "Build the fuzz targets with libFuzzer (clang)" OFF)
# The CLI's and the tests' files each spend most of their compile time on the same headers
# (CLI11, nlohmann/json, GoogleTest); compiled a few files at a time, those are parsed and
# generated once per batch: a clean Release build took 608 -> 320 CPU-seconds (309 -> 165 s on
# 2 cores), the sanitizer build 891 -> 395. Off checks that every file still compiles alone.
option(IMD_UNITY_BUILD "Compile the CLI and the tests in batches of files" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(IMD_WERROR)
  add_compile_options(-Werror)
endif()
if(IMD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(IMD_SANITIZE)
  # GCC 12 reports false maybe-uninitialized warnings inside <regex> and <functional> once
  # sanitizer instrumentation is on; the Release build keeps the warning.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Vulkan REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# ROS bags: ROS 2's .db3 files (the sqlite3 C API) and ROS 1's bz2 chunks.
find_package(SQLite3 REQUIRED)
find_package(BZip2 REQUIRED)
# Model folders' checksums (SHA-256, as sha256sum prints it).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_program(FLATC flatc REQUIRED)
# The Python package is built with Debian's python3 and pybind11 (not whatever python3 comes
# first on PATH), so that it imports in the interpreter `make install-python` installs it for.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
set(IMD_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
# Relative to the install prefix, where Debian's python3 looks under both /usr/local (make
# install-python) and /usr (the .deb); relative, so that --prefix and CPack move it too.
set(IMD_INSTALL_PYTHONDIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE PATH "where the imd Python package is installed, under the prefix")

# AEDAT 4 flatbuffer schemas → C++ headers at build time.
set(IMD_FBS io_header event_packet imu_packet)
set(IMD_FBS_HEADERS)
foreach(schema ${IMD_FBS})
  set(header ${CMAKE_BINARY_DIR}/generated/${schema}_generated.h)
  add_custom_command(OUTPUT ${header}
    COMMAND ${FLATC} --cpp --no-warnings -o ${CMAKE_BINARY_DIR}/generated ${CMAKE_SOURCE_DIR}/src/io/aedat4/${schema}.fbs
    DEPENDS ${CMAKE_SOURCE_DIR}/src/io/aedat4/${schema}.fbs
    COMMENT "flatc ${schema}.fbs")
  list(APPEND IMD_FBS_HEADERS ${header})
endforeach()
add_custom_target(imd_flatbuffers DEPENDS ${IMD_FBS_HEADERS})

enable_testing()
add_subdirectory(src)
add_subdirectory(host)
if(IMD_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(python)
add_subdirectory(examples)
add_subdirectory(ros)
add_subdirectory(docs)
add_subdirectory(tests)
add_subdirectory(tests/fuzz)
if(IMD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(cmake/install.cmake)
include(cmake/packaging.cmake)
add_subdirectory(tests/install)
