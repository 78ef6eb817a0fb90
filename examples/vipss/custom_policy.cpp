// loft::Vipss with a user-written eigen policy: plain power iteration on H^{-1} (the family's
// apply_inverse), instead of the default Lanczos. Prints the energies of both on a 3D torus.
#include <cmath>
#include <cstdio>

#include "loft/vipss.hpp"

struct PowerIteration {  // models the eigen policy concept (see loft/vipss/lanczos_eigen.hpp)
  template <class Family>
  loft::Info compute(const Family& family, Eigen::Ref<Eigen::MatrixXd> V,
                     const loft::VipssParams<double>& params) {
    Eigen::MatrixXd X = Eigen::MatrixXd::Ones(family.rows(), family.count()), Y = X;
    for (Eigen::Index i = 0; i < X.rows(); ++i) X.row(i) *= std::cos(0.37 * double(i));
    for (int it = 0; it < params.eigen_max_iterations; ++it) {
      family.apply_inverse(X, Y);  // column j: H(lambda_j)^{-1} x_j
      X = Y.colwise().normalized();
    }
    V = X;
    return loft::Info::Success;
  }
};

int main() {
  const int nu = 16, nv = 8;
  Eigen::MatrixXd P(nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * (i + 0.5 * (j % 2)) / nu, v = 2 * M_PI * j / nv;
      P.row(i * nv + j) << (1 + 0.4 * std::cos(v)) * std::cos(u),
          (1 + 0.4 * std::cos(v)) * std::sin(u), 0.4 * std::sin(v);
    }
  loft::Vipss<3> standard(P);
  loft::Vipss<3, double, loft::TriharmonicKernel, loft::CholeskySolver<double>, PowerIteration>
      custom;
  custom.compute(P);
  std::printf("default policies: energy %.8g (%d iterations)\n", standard.energy(),
              standard.iterations());
  std::printf("power iteration : energy %.8g (%d iterations)\n", custom.energy(),
              custom.iterations());
  return 0;
}
