# exoleg_instances: the heaviest templates of linear/analysis.hpp and control/care.hpp
# (cmake/instances/exoleg_instances.hpp lists them) compiled once for float and once for double,
# in two translation units that build in parallel. exoleg_use_instances(target) links them and
# force-includes their extern declarations, so the target's own sources do not instantiate
# them again. For exoleg's own programs only (tests, the CLI); never part of the installed
# library. EXOLEG_EXTERN_TEMPLATES=OFF turns it off (every source instantiates what it uses).
option(EXOLEG_EXTERN_TEMPLATES "Compile the heavy analysis/CARE templates once (exoleg_instances)"
       ON)
if(EXOLEG_EXTERN_TEMPLATES AND NOT TARGET exoleg_instances)
  set(dir "${PROJECT_SOURCE_DIR}/cmake/instances")
  add_library(exoleg_instances STATIC "${dir}/instances_float.cpp" "${dir}/instances_double.cpp")
  target_include_directories(exoleg_instances PRIVATE "${dir}")
  target_link_libraries(exoleg_instances PUBLIC exoleg::exoleg PRIVATE exoleg::warnings)
endif()

# exoleg_use_instances(target [NO_FORCE_INCLUDE]): NO_FORCE_INCLUDE for a target whose
# precompiled header includes exoleg_instances.hpp itself (it sees EXOLEG_USE_INSTANCES and the
# include directory), since a precompiled header must come before any other force-included file.
function(exoleg_use_instances target)
  if(EXOLEG_EXTERN_TEMPLATES)
    target_link_libraries(${target} PRIVATE exoleg_instances)
    target_compile_definitions(${target} PRIVATE EXOLEG_USE_INSTANCES=1)
    target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}/cmake/instances")
    if(NOT "NO_FORCE_INCLUDE" IN_LIST ARGN)
      target_compile_options(
        ${target}
        PRIVATE "SHELL:-include ${PROJECT_SOURCE_DIR}/cmake/instances/exoleg_instances.hpp")
    endif()
  endif()
endfunction()
