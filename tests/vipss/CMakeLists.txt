loft_add_test(test_vipss SOURCES vipss.cpp hermite.cpp policies.cpp LIBS loft_vipss_instances)

# The adapter policies run the shared policy body (policy_checks.hpp); each source is compiled
# only when its adapter target exists.
set(_vipss_adapter_srcs "")
set(_vipss_adapter_libs "")
foreach(_a IN ITEMS spectra lapacke lbfgspp nlopt)
  if(TARGET loft::${_a})
    list(APPEND _vipss_adapter_srcs adapters_${_a}.cpp)
    list(APPEND _vipss_adapter_libs loft::${_a})
  endif()
endforeach()
if(_vipss_adapter_srcs)
  loft_add_test(test_vipss_adapters SOURCES ${_vipss_adapter_srcs} LIBS ${_vipss_adapter_libs} loft_vipss_instances)
endif()
