#include "ccflutter/aero/theodorsen.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ccflutter/core/error.hpp"

namespace ccflutter::aero {

std::complex<double> theodorsen(double k) {
  if (!(k > 0.0) || !std::isfinite(k)) {
    throw Error(fmt::format("theodorsen: reduced frequency must be > 0 and finite, got {}", k));
  }
  // Hankel functions of the second kind, H_n = J_n - i Y_n.
  const std::complex<double> H0(std::cyl_bessel_j(0.0, k), -std::cyl_neumann(0.0, k));
  const std::complex<double> H1(std::cyl_bessel_j(1.0, k), -std::cyl_neumann(1.0, k));
  const std::complex<double> i(0.0, 1.0);
  return H1 / (H1 + i * H0);
}

}  // namespace ccflutter::aero
