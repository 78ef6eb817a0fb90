/// \file
/// \brief Umbrella header of loft's VIPSS module (dissertation ch. 4): `loft::Vipss`, its
/// parameters, the interpolant, the kernel and the default policies. Needs only Eigen.
#ifndef LOFT_VIPSS_HPP
#define LOFT_VIPSS_HPP

#include "loft/vipss/cholesky_solver.hpp"
#include "loft/vipss/energy_matrix.hpp"
#include "loft/vipss/hermite_interpolant.hpp"
#include "loft/vipss/hermite_system.hpp"
#include "loft/vipss/lanczos_eigen.hpp"
#include "loft/vipss/sphere_lbfgs.hpp"
#include "loft/vipss/triharmonic_kernel.hpp"
#include "loft/vipss/vipss.hpp"
#include "loft/vipss/vipss_params.hpp"

#endif  // LOFT_VIPSS_HPP
