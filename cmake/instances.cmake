# exoleg_instances_float, exoleg_instances_double: the heaviest templates of linear/analysis.hpp
# and control/care.hpp (cmake/instances/exoleg_instances.hpp lists them) compiled once per
# scalar, each in its own translation unit and library, so that a program links only the scalar
# it uses (the CLI is double only: the float unit is one of the two heaviest of its build).
# exoleg_use_instances(target) links them and force-includes their extern declarations, so the
# target's own sources do not instantiate them again. For exoleg's own programs only (tests,
# the CLI); never part of the installed library. EXOLEG_EXTERN_TEMPLATES=OFF turns it off
# (every source instantiates what it uses).
option(EXOLEG_EXTERN_TEMPLATES "Compile the heavy analysis/CARE templates once (exoleg_instances)"
       ON)
if(EXOLEG_EXTERN_TEMPLATES AND NOT TARGET exoleg_instances_double)
  set(dir "${PROJECT_SOURCE_DIR}/cmake/instances")
  foreach(scalar float double)
    # EXCLUDE_FROM_ALL: built only for the programs that link it
    add_library(exoleg_instances_${scalar} STATIC EXCLUDE_FROM_ALL "${dir}/instances_${scalar}.cpp")
    target_include_directories(exoleg_instances_${scalar} PRIVATE "${dir}")
    target_link_libraries(exoleg_instances_${scalar} PUBLIC exoleg::exoleg
                          PRIVATE exoleg::warnings)
  endforeach()
endif()

# exoleg_use_instances(target [NO_FORCE_INCLUDE] [DOUBLE_ONLY]): NO_FORCE_INCLUDE for a target
# whose precompiled header includes exoleg_instances.hpp itself (it sees EXOLEG_USE_INSTANCES
# and the include directory), since a precompiled header must come before any other
# force-included file. DOUBLE_ONLY links the double instances alone: a float use of one of
# them is then an undefined reference at link time, never a silent second copy.
function(exoleg_use_instances target)
  if(EXOLEG_EXTERN_TEMPLATES)
    target_link_libraries(${target} PRIVATE exoleg_instances_double)
    if(NOT "DOUBLE_ONLY" IN_LIST ARGN)
      target_link_libraries(${target} PRIVATE exoleg_instances_float)
    endif()
    target_compile_definitions(${target} PRIVATE EXOLEG_USE_INSTANCES=1)
    target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}/cmake/instances")
    if(NOT "NO_FORCE_INCLUDE" IN_LIST ARGN)
      target_compile_options(
        ${target}
        PRIVATE "SHELL:-include ${PROJECT_SOURCE_DIR}/cmake/instances/exoleg_instances.hpp")
    endif()
  endif()
endfunction()
