// A plain file that keeps its folder's rule (the layering test's control
// case; never compiled). Comments may name dds/dds.h or steady_clock.
#include <cmath>

double induced_velocity_mps(double thrust_N, double area_m2, double rho) { return std::sqrt(thrust_N / (2.0 * rho * area_m2)); }
