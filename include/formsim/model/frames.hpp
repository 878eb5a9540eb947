#pragma once
/// @file
/// The frame convention of the MuJoCo world (fixed):
///
///   MuJoCo world W is ENU: x = East, y = North, z = Up.
///
/// So a North/East pair p_ne = (p_N, p_E) sits at p_W = (p_E, p_N, up), and p_ne = (y, x). The
/// top-down camera `top` has the world's axes (looking along -z), which puts North up and East to
/// the right in its image. Vehicle bodies are FLU (x forward, y left, z up); at zero yaw the body
/// x axis points East. Everything formsim outputs uses North/East names; only this header and the
/// MuJoCo adapter see x/y.

#include <Eigen/Dense>

#include "formsim/core/types.hpp"

namespace formsim {

/// (p_N, p_E), up -> (x = East, y = North, z = up).
inline Eigen::Vector3d EnuFromNe(const Vector2d& p_ne, double up) {
  return Eigen::Vector3d(p_ne.y(), p_ne.x(), up);
}

/// (x = East, y = North, z) -> (p_N, p_E).
inline Vector2d NeFromEnu(const Eigen::Vector3d& p_W) { return Vector2d(p_W.y(), p_W.x()); }

/// A horizontal (N, E) vector to W's (x, y) = (E, N).
inline Eigen::Vector2d XyFromNe(const Vector2d& v_ne) {
  return Eigen::Vector2d(v_ne.y(), v_ne.x());
}

}  // namespace formsim
