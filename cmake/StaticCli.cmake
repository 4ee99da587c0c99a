# The adrcert program linked fully static (ADRCERT_STATIC_CLI; README "Performance").
#
# On this project's VMs a process pays for every page it maps: the dynamic program maps ~50
# windows of libc, libm and ld.so besides its own, and its own hot code lies scattered over
# 4 MB of text. Linked static, with unused sections dropped and the functions the default
# job runs laid out together (lld's --symbol-ordering-file, from a callgrind profile of the
# first link: apps/CMakeLists.txt, scripts/hot_functions.sh), `adrcert bandwidth` maps ~95
# pages' worth of faults instead of ~165.
#
# Debian ships static archives of glibc and libstdc++ but not of NLopt, so NLopt 2.7.1 is
# built here from Debian's own source tarball (nlopt_2.7.1.orig.tar.gz of bookworm's
# nlopt 2.7.1-5, whose patches touch only packaging), SHA-256 checked, with the options of
# Debian's libnlopt0 (C algorithms only). Its headers are the ones the library compiles
# against (/usr/include/nlopt.h of libnlopt-dev 2.7.1): the version is checked. The library
# and its other consumers (tests, Python module) keep the shared NLopt.
#
# Where anything is missing (another NLopt version, no lld, no static glibc, no network and
# no ADRCERT_NLOPT_SOURCE), the program is linked as before (static libstdc++ and libgcc only)
# and configuring says why. Sets ADRCERT_STATIC_CLI_ACTIVE and, when on,
# ADRCERT_STATIC_NLOPT_LIBRARY and the target adrcert_nlopt_static.

set(ADRCERT_STATIC_CLI_ACTIVE OFF)
set(ADRCERT_NLOPT_SOURCE "" CACHE FILEPATH
  "Debian's nlopt_2.7.1.orig.tar.gz for ADRCERT_STATIC_CLI (downloaded from deb.debian.org when empty)")

function(_adrcert_static_cli_off why)
  message(STATUS "adrcert program: dynamic glibc and NLopt (${why})")
endfunction()

if(NOT ADRCERT_STATIC_CLI OR NOT ADRCERT_BUILD_CLI)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU" OR ADRCERT_SANITIZE OR ADRCERT_BUILD_FUZZ)
  _adrcert_static_cli_off("GCC without sanitizers only")
  return()
endif()

find_package(NLopt REQUIRED)
if(NOT NLOPT_VERSION VERSION_EQUAL 2.7.1)
  _adrcert_static_cli_off("the system NLopt is ${NLOPT_VERSION}; the static one is built from 2.7.1")
  return()
endif()

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_LINK_OPTIONS -static -fuse-ld=lld)
check_cxx_source_compiles("#include <cstdio>\nint main() { std::puts(\"\"); }"
                          ADRCERT_HAVE_STATIC_LLD_LINK)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT ADRCERT_HAVE_STATIC_LLD_LINK)
  _adrcert_static_cli_off("no static glibc/libstdc++ or no lld (Debian: libc6-dev, lld)")
  return()
endif()

set(_nlopt_sha256 db88232fa5cef0ff6e39943fc63ab6074208831dc0031cf1545f6ecd31ae2a1a)
set(_nlopt_tarball "${ADRCERT_NLOPT_SOURCE}")
if(NOT _nlopt_tarball)
  set(_nlopt_tarball ${PROJECT_BINARY_DIR}/_deps/nlopt_2.7.1.orig.tar.gz)
  set(_have "")
  if(EXISTS ${_nlopt_tarball})
    file(SHA256 ${_nlopt_tarball} _have)
  endif()
  if(NOT _have STREQUAL _nlopt_sha256)
    message(STATUS "Downloading Debian's nlopt_2.7.1.orig.tar.gz (2 MB) for the static program")
    file(DOWNLOAD http://deb.debian.org/debian/pool/main/n/nlopt/nlopt_2.7.1.orig.tar.gz
         ${_nlopt_tarball} EXPECTED_HASH SHA256=${_nlopt_sha256} TIMEOUT 60 STATUS _status)
    list(GET _status 0 _code)
    if(NOT _code EQUAL 0)
      list(GET _status 1 _text)
      file(REMOVE ${_nlopt_tarball})
      _adrcert_static_cli_off("NLopt's source could not be downloaded: ${_text}; "
                              "set ADRCERT_NLOPT_SOURCE to a local copy")
      return()
    endif()
  endif()
endif()
if(NOT EXISTS ${_nlopt_tarball})
  _adrcert_static_cli_off("ADRCERT_NLOPT_SOURCE = ${_nlopt_tarball} does not exist")
  return()
endif()

include(ExternalProject)
set(_prefix ${PROJECT_BINARY_DIR}/_deps/nlopt-static)
set(ADRCERT_STATIC_NLOPT_LIBRARY ${_prefix}/lib/libnlopt.a)
ExternalProject_Add(adrcert_nlopt_static
  URL ${_nlopt_tarball}
  URL_HASH SHA256=${_nlopt_sha256}
  DOWNLOAD_EXTRACT_TIMESTAMP TRUE
  PREFIX ${_prefix}
  INSTALL_DIR ${_prefix}
  CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=<INSTALL_DIR>
             -DCMAKE_INSTALL_LIBDIR=lib -DBUILD_SHARED_LIBS=OFF -DNLOPT_CXX=OFF
             -DNLOPT_PYTHON=OFF -DNLOPT_OCTAVE=OFF -DNLOPT_MATLAB=OFF -DNLOPT_GUILE=OFF
             -DNLOPT_SWIG=OFF -DNLOPT_TESTS=OFF -DCMAKE_C_FLAGS=-ffunction-sections
  BUILD_BYPRODUCTS ${ADRCERT_STATIC_NLOPT_LIBRARY}
  LOG_CONFIGURE TRUE LOG_BUILD TRUE LOG_INSTALL TRUE LOG_OUTPUT_ON_FAILURE TRUE)
set(ADRCERT_STATIC_CLI_ACTIVE ON)
message(STATUS "adrcert program: fully static, NLopt 2.7.1 built from Debian's source")
