#pragma once
/// \file
/// \brief Small device-callable 3-vector and unit quaternion types.

#include "core/Math.hpp"

namespace oredem {

/// \brief A 3-vector of doubles (position, velocity, force, ...).
struct Vec3 {
  double x = 0, y = 0, z = 0;

  KOKKOS_INLINE_FUNCTION constexpr Vec3() = default;
  KOKKOS_INLINE_FUNCTION constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}

  KOKKOS_INLINE_FUNCTION double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  KOKKOS_INLINE_FUNCTION double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

  KOKKOS_INLINE_FUNCTION Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  KOKKOS_INLINE_FUNCTION Vec3& operator-=(const Vec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  KOKKOS_INLINE_FUNCTION Vec3& operator*=(double s) { x *= s; y *= s; z *= s; return *this; }
};

KOKKOS_INLINE_FUNCTION constexpr Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
KOKKOS_INLINE_FUNCTION constexpr Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
KOKKOS_INLINE_FUNCTION constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
KOKKOS_INLINE_FUNCTION constexpr Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_INLINE_FUNCTION constexpr Vec3 operator*(const Vec3& a, double s) { return {s * a.x, s * a.y, s * a.z}; }
KOKKOS_INLINE_FUNCTION constexpr Vec3 operator/(const Vec3& a, double s) { return {a.x / s, a.y / s, a.z / s}; }

/// \brief Dot product.
KOKKOS_INLINE_FUNCTION constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
/// \brief Cross product.
KOKKOS_INLINE_FUNCTION constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// \brief Squared Euclidean norm.
KOKKOS_INLINE_FUNCTION constexpr double norm2(const Vec3& a) { return dot(a, a); }
/// \brief Euclidean norm.
KOKKOS_INLINE_FUNCTION double norm(const Vec3& a) { return math::sqrt(dot(a, a)); }
/// \brief a / |a|, or the zero vector for a zero input.
KOKKOS_INLINE_FUNCTION Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return n > 0 ? a / n : Vec3{};
}
/// \brief Component-wise product.
KOKKOS_INLINE_FUNCTION constexpr Vec3 hadamard(const Vec3& a, const Vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

/// \brief A unit quaternion w + x i + y j + z k for orientations (body frame to world frame).
struct Quat {
  double w = 1, x = 0, y = 0, z = 0;

  KOKKOS_INLINE_FUNCTION constexpr Quat() = default;
  KOKKOS_INLINE_FUNCTION constexpr Quat(double w_, double x_, double y_, double z_) : w(w_), x(x_), y(y_), z(z_) {}

  /// \brief Rotation of \p angle radians about the unit vector \p axis.
  KOKKOS_INLINE_FUNCTION static Quat from_axis_angle(const Vec3& axis, double angle) {
    const Vec3 u = normalized(axis);
    const double s = math::sin(0.5 * angle);
    return {math::cos(0.5 * angle), s * u.x, s * u.y, s * u.z};
  }
  /// \brief The vector part.
  KOKKOS_INLINE_FUNCTION constexpr Vec3 vec() const { return {x, y, z}; }
};

/// \brief Hamilton product a * b (apply b, then a).
KOKKOS_INLINE_FUNCTION constexpr Quat operator*(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
/// \brief Conjugate (the inverse of a unit quaternion).
KOKKOS_INLINE_FUNCTION constexpr Quat conj(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
/// \brief q / |q|.
KOKKOS_INLINE_FUNCTION Quat normalized(const Quat& q) {
  const double n = math::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}
/// \brief Rotates v by the unit quaternion q (body to world when q is an orientation).
KOKKOS_FORCEINLINE_FUNCTION constexpr Vec3 rotate(const Quat& q, const Vec3& v) {
  const Vec3 u = q.vec();
  const Vec3 t = 2.0 * cross(u, v);
  return v + q.w * t + cross(u, t);
}
/// \brief Rotates v by the inverse of q (world to body).
KOKKOS_FORCEINLINE_FUNCTION constexpr Vec3 rotate_inverse(const Quat& q, const Vec3& v) { return rotate(conj(q), v); }

}  // namespace oredem
