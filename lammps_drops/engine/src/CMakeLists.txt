# lammps-drops: the sph/tabeos pair style and fix sph/drops as a LAMMPS plugin (dropsplugin.so),
# built against a LAMMPS other than the PyPI wheel (pip install builds it for the wheel itself).
#
#   cmake -S lammps_drops/engine/src -B build-plugin -DLAMMPS_SOURCE_DIR=/path/to/lammps/src
#   cmake --build build-plugin            # -> build-plugin/dropsplugin.so
#
# LAMMPS_SOURCE_DIR: the src/ folder of the LAMMPS source tree the cluster's lmp was built from
# (its headers and version.h); or LAMMPS_HEADER_DIR, a folder of installed LAMMPS headers, with
# LAMMPS_VERSION_STRING given ("22 Jul 2025": the plugin must be built for the LAMMPS that loads it;
# the loader checks nothing).  LAMMPS_SIZES must match that build (smallbig is LAMMPS's default).
# MPI: the MPI that LAMMPS was built with (find_package(MPI)), or MPI_INCLUDE_DIR, a folder holding
# its mpi.h (the plugin needs only the header: its MPI symbols come from the lmp process).
#
# SPDX-License-Identifier: GPL-2.0-or-later
cmake_minimum_required(VERSION 3.16)
project(lammps_drops_plugin LANGUAGES CXX)

set(LAMMPS_SOURCE_DIR "" CACHE PATH "src/ folder of a LAMMPS source tree")
set(LAMMPS_HEADER_DIR "" CACHE PATH "a folder of installed LAMMPS headers (pair.h, fix.h, ...)")
set(LAMMPS_VERSION_STRING "" CACHE STRING "the LAMMPS version string, e.g. '22 Jul 2025' (read from version.h if empty)")
set(LAMMPS_SIZES "smallbig" CACHE STRING "LAMMPS integer sizes: smallbig, bigbig or smallsmall")
set(MPI_INCLUDE_DIR "" CACHE PATH "a folder with mpi.h, instead of find_package(MPI)")

if(LAMMPS_SOURCE_DIR)
  set(_lammps_include "${LAMMPS_SOURCE_DIR}")
elseif(LAMMPS_HEADER_DIR)
  set(_lammps_include "${LAMMPS_HEADER_DIR}")
else()
  message(FATAL_ERROR "give -DLAMMPS_SOURCE_DIR=<lammps>/src or -DLAMMPS_HEADER_DIR=<folder of LAMMPS headers>")
endif()
foreach(_header pair.h fix.h atom.h neigh_list.h)
  if(NOT EXISTS "${_lammps_include}/${_header}")
    message(FATAL_ERROR "${_lammps_include} has no ${_header}: not a LAMMPS src/ or header folder")
  endif()
endforeach()

if(NOT LAMMPS_VERSION_STRING)
  if(EXISTS "${_lammps_include}/version.h")
    file(STRINGS "${_lammps_include}/version.h" _version REGEX "#define LAMMPS_VERSION ")
    string(REGEX REPLACE ".*\"(.*)\".*" "\\1" LAMMPS_VERSION_STRING "${_version}")
  else()
    message(FATAL_ERROR "${_lammps_include} has no version.h: give -DLAMMPS_VERSION_STRING=\"22 Jul 2025\" "
                        "(lmp -h prints the version of the LAMMPS that will load the plugin)")
  endif()
endif()
message(STATUS "lammps-drops plugin for LAMMPS '${LAMMPS_VERSION_STRING}' (${LAMMPS_SIZES}), headers ${_lammps_include}")

string(TOUPPER "${LAMMPS_SIZES}" _sizes)
if(NOT _sizes MATCHES "^(SMALLBIG|BIGBIG|SMALLSMALL)$")
  message(FATAL_ERROR "LAMMPS_SIZES=${LAMMPS_SIZES}: allowed smallbig, bigbig, smallsmall")
endif()

file(GLOB _sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_library(dropsplugin MODULE ${_sources})
set_target_properties(dropsplugin PROPERTIES PREFIX "" SUFFIX ".so" CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                      CXX_EXTENSIONS OFF)
target_include_directories(dropsplugin PRIVATE "${_lammps_include}")
target_compile_definitions(dropsplugin PRIVATE LAMMPS_${_sizes} MPICH_SKIP_MPICXX OMPI_SKIP_MPICXX
                           "LAMMPS_DROPS_LAMMPS_VERSION=\"${LAMMPS_VERSION_STRING}\"")
# the flags setup.py uses: neither changes a result; together they let the kernel pass vectorise
target_compile_options(dropsplugin PRIVATE -O3 -fno-math-errno -fno-trapping-math)
if(MPI_INCLUDE_DIR)
  target_include_directories(dropsplugin PRIVATE "${MPI_INCLUDE_DIR}")
else()
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(dropsplugin PRIVATE MPI::MPI_CXX)
endif()
# no LAMMPS on the link line: its symbols come from the lmp process that loads the plugin
