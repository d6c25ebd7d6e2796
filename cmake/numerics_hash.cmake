# The numerics hash, run at build time (and by tests) in script mode:
#   cmake -DROOT=<source dir> -DTOOLCHAIN=<text> [-DOUTPUT=<file.cpp>] [-DMANIFEST=<file>]
#         [-DHASH_FILE=<file>] -P cmake/numerics_hash.cmake
# SHA-256 of a manifest: the line "toolchain <TOOLCHAIN>" (compiler, version, build type, flags,
# Eigen version: they can change the last bits of a result) and one line "<sha256>  <path>" per
# numerics source of cmake/numerics_sources.cmake, sorted by path. OUTPUT gets the C++ definition
# of ccflutter::numerics_hash(), MANIFEST the manifest itself, HASH_FILE the bare hex hash.
cmake_minimum_required(VERSION 3.20)
if(NOT DEFINED ROOT)
  message(FATAL_ERROR "numerics_hash.cmake: -DROOT=<source dir> is required")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/numerics_sources.cmake)
ccflutter_numerics_sources(${ROOT} files)

set(manifest "ccflutter numerics\ntoolchain ${TOOLCHAIN}\n")
list(LENGTH files count)
foreach(f IN LISTS files)
  if(NOT EXISTS ${ROOT}/${f})
    message(FATAL_ERROR "numerics_hash.cmake: numerics source ${ROOT}/${f} is missing")
  endif()
  file(SHA256 ${ROOT}/${f} digest)
  string(APPEND manifest "${digest}  ${f}\n")
endforeach()
string(SHA256 hash "${manifest}")

if(DEFINED MANIFEST)
  file(WRITE ${MANIFEST} "${manifest}")
endif()
if(DEFINED HASH_FILE)
  file(WRITE ${HASH_FILE} "${hash}\n")
endif()
if(DEFINED OUTPUT)
  file(WRITE ${OUTPUT}
       "// Generated at build time by cmake/numerics_hash.cmake from ${count} numerics sources;\n"
       "// do not edit. The manifest of hashed files is numerics_manifest.txt beside this file.\n"
       "#include \"ccflutter/core/version.hpp\"\n\n"
       "namespace ccflutter {\n"
       "const char* numerics_hash() { return \"${hash}\"; }\n"
       "}  // namespace ccflutter\n")
endif()
