// The default VIPSS pipelines, compiled once for loft's own executables (target
// loft_vipss_instances, cmake/LoftDev.cmake). Every translation unit that links the target sees
// LOFT_VIPSS_EXTERN_TEMPLATES and does not compile them again: one such instantiation costs about
// 50 CPU-seconds at -O3 (docs/development.md). Users of the header-only library are not affected.
#include "loft/vipss/vipss.hpp"

template class loft::Vipss<2>;
template class loft::Vipss<3>;
