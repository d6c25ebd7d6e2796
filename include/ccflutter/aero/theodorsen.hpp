#pragma once
// Theodorsen's function C(k) = H1(k) / (H1(k) + i H0(k)), H_n = J_n - i Y_n (Hankel, 2nd kind).

#include <complex>

namespace ccflutter::aero {

/// C(k) for reduced frequency k = w b / V > 0.
std::complex<double> theodorsen(double k);

}  // namespace ccflutter::aero
