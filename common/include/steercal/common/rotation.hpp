#pragma once
// Rotation matrices templated on the scalar type, so the same kinematics serves double,
// Ceres Jets (exact derivatives) and, later, a symbolic type.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <type_traits>

namespace ceres {
template <typename T, int N>
struct Jet;
}  // namespace ceres

namespace steercal {

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;

/// The real part of a scalar: itself for double, the value part of a Jet.
inline double scalarValue(double x) {
  return x;
}
template <typename T, int N>
double scalarValue(const ceres::Jet<T, N>& x) {
  return scalarValue(x.a);
}

/// Rodrigues' formula: rotation by `angle` about the unit vector `axis`.
template <typename T>
Matrix3<T> axisAngleRotation(const Eigen::Vector3d& axis, const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle);
  const T s = sin(angle);
  const T v = T(1.0) - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Matrix3<T> r;
  r(0, 0) = c + x * x * v;
  r(0, 1) = x * y * v - z * s;
  r(0, 2) = x * z * v + y * s;
  r(1, 0) = y * x * v + z * s;
  r(1, 1) = c + y * y * v;
  r(1, 2) = y * z * v - x * s;
  r(2, 0) = z * x * v - y * s;
  r(2, 1) = z * y * v + x * s;
  r(2, 2) = c + z * z * v;
  return r;
}

/// Rx(φ), the roll rotation of docs/conventions.md.
template <typename T>
Matrix3<T> rotationX(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  Matrix3<T> r;
  r << T(1.0), T(0.0), T(0.0), T(0.0), c, -s, T(0.0), s, c;
  return r;
}

template <typename T>
Matrix3<T> rotationY(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  Matrix3<T> r;
  r << c, T(0.0), s, T(0.0), T(1.0), T(0.0), -s, T(0.0), c;
  return r;
}

template <typename T>
Matrix3<T> rotationZ(const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  Matrix3<T> r;
  r << c, -s, T(0.0), s, c, T(0.0), T(0.0), T(0.0), T(1.0);
  return r;
}

template <typename T>
Vector3<T> toScalar(const Eigen::Vector3d& v) {
  return v.template cast<T>();
}

}  // namespace steercal
