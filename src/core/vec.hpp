// Small vector vocabulary shared by the whole engine.
#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace demcrete {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Index = std::uint32_t;  // particle and interaction indices (up to 4e9)

inline constexpr double kPi = 3.14159265358979323846;

inline double deg_to_rad(double deg) { return deg * kPi / 180.0; }

}  // namespace demcrete
