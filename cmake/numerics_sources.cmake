# The numerics sources (docs/DESIGN.md §4, case keys): every file whose content can change a
# computed result. Their hash (cmake/numerics_hash.cmake) is part of every case key, so editing
# any of them, even a comment, gives every case a new key and the cache recomputes it.
#
#   src/core, src/structure, src/aero, src/stability and the same folders under include/ccflutter/:
#     units, ISA, beam elements, modes, aerodynamics, airfoil lookup, blowing, state matrix,
#     eigen solvers, tracking, crossings (all of each folder, recursively);
#   src/study/config.cpp, include/ccflutter/study/config.hpp: the conversion of a resolved config
#     into a CaseDefinition, with the defaults of every optional key (a changed default changes
#     results without changing the config text the key hashes);
#   src/study/value.cpp, include/ccflutter/study/value.hpp: YAML scalars to numbers.
#
# Not numerics: study expansion, layering and the key itself (their output, the resolved config,
# is hashed directly), the runner, the cache, HDF5 output, the CLI. Airfoil table files enter
# the key by their content hash (src/study/case_key.cpp).
set(CCFLUTTER_NUMERICS_FOLDERS
    src/core src/structure src/aero src/stability
    include/ccflutter/core include/ccflutter/structure include/ccflutter/aero
    include/ccflutter/stability)
set(CCFLUTTER_NUMERICS_FILES
    src/study/config.cpp include/ccflutter/study/config.hpp
    src/study/value.cpp include/ccflutter/study/value.hpp)

# The numerics sources under `root`, relative to it, sorted.
function(ccflutter_numerics_sources root out)
  set(files ${CCFLUTTER_NUMERICS_FILES})
  foreach(folder IN LISTS CCFLUTTER_NUMERICS_FOLDERS)
    if(CMAKE_SCRIPT_MODE_FILE)
      file(GLOB_RECURSE found LIST_DIRECTORIES false RELATIVE ${root} ${root}/${folder}/*)
    else()
      file(GLOB_RECURSE found LIST_DIRECTORIES false CONFIGURE_DEPENDS RELATIVE ${root}
           ${root}/${folder}/*)
    endif()
    list(APPEND files ${found})
  endforeach()
  list(REMOVE_DUPLICATES files)
  list(SORT files)
  set(${out} ${files} PARENT_SCOPE)
endfunction()
