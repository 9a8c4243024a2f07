#pragma once
// Fixed-step integrators, kept apart from the model so they can be swapped:
// they only see a derivative callable x -> dx/dt. The flight model steps at
// 0.01 s with classical RK4 (blade, inflow and body states together); the
// model's normalize() (unit quaternion, azimuth wrap) runs after each step.

#include "fdm/aircraft/model.hpp"

namespace pilcfd::fdm {

inline constexpr double default_step_s = 0.01;

template <class Vector, class Derivative>
Vector rk4_step(const Vector& x, double dt_s, Derivative&& f) {
  const Vector k1 = f(x);
  const Vector k2 = f(Vector(x + 0.5 * dt_s * k1));
  const Vector k3 = f(Vector(x + 0.5 * dt_s * k2));
  const Vector k4 = f(Vector(x + dt_s * k3));
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// One flight-model step with inputs held over the step.
inline void step(const Model& model, StateVector& x, const ModelInputs& in, double dt_s = default_step_s) {
  x = rk4_step(x, dt_s, [&](const StateVector& s) { return model.derivative(s, in); });
  model.normalize(x);
}

}  // namespace pilcfd::fdm
