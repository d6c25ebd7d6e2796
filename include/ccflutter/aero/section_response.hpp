#pragma once
// Module check of the section aerodynamics (the `ccflutter aero` driver): transfer functions at
// reduced frequencies k = w b / V and indicial (step) responses at s = 2 V t / c, with inputs
// alpha at the quarter chord and q = theta_dot c / V and moments about the quarter chord.
// Wagner and quasi-steady include their apparent mass in the transfer functions; the step
// responses omit the impulse (a Dirac delta at s = 0) of the apparent mass but keep its
// non-impulsive pitch-rate couple -(pi/8) q in CM_q. s = infinity gives the steady values.

#include <complex>
#include <vector>

#include "ccflutter/aero/section_model.hpp"

namespace ccflutter::aero {

struct SectionResponse {
  double k;
  std::complex<double> CL_alpha, CL_q, CM_alpha, CM_q;
};

struct SectionStep {
  double s;
  double CL_alpha, CL_q, CM_alpha, CM_q;
};

/// H(ik) of the section at Mach `mach` (V = M a for an arbitrary a; only k and M matter).
std::vector<SectionResponse> section_frequency_response(AeroModel model,
                                                        const SectionAirfoil& airfoil, double mach,
                                                        const std::vector<double>& k,
                                                        const IndicialCoefficients& c = {});

/// Unit-step responses at s = 2 V t / c (closed form for the diagonal state matrix).
std::vector<SectionStep> section_step_response(AeroModel model, const SectionAirfoil& airfoil,
                                               double mach, const std::vector<double>& s,
                                               const IndicialCoefficients& c = {});

}  // namespace ccflutter::aero
