# Defines loft::<adapter> INTERFACE targets for every optional dependency that is found and
# enabled (LOFT_WITH_<DEP>, default ON). Each target links loft::loft and the dependency and
# defines LOFT_HAVE_<DEP>. Sets LOFT_ADAPTERS_FOUND to the list of adapters defined.
include(LoftAdapterDeps)
set(LOFT_ADAPTERS_FOUND "")
foreach(_a IN LISTS LOFT_KNOWN_ADAPTERS)
  string(TOUPPER "${_a}" _A)
  set(_default ON)
  if(_a STREQUAL "tetgen")
    set(_default OFF) # AGPL-3+: opt in
  endif()
  option(LOFT_WITH_${_A} "Build the loft::${_a} adapter if its package is found" ${_default})
  if(LOFT_WITH_${_A})
    loft_find_adapter_dep(${_a})
    if(LOFT_DEP_${_a}_FOUND)
      add_library(loft_${_a} INTERFACE)
      add_library(loft::${_a} ALIAS loft_${_a})
      set_target_properties(loft_${_a} PROPERTIES EXPORT_NAME ${_a})
      target_link_libraries(loft_${_a} INTERFACE loft ${LOFT_DEP_${_a}_TARGETS})
      target_compile_definitions(loft_${_a} INTERFACE LOFT_HAVE_${_A}=1)
      list(APPEND LOFT_ADAPTERS_FOUND ${_a})
    endif()
  endif()
endforeach()
