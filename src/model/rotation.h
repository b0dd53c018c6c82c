// SO(3) helpers. Rotation matrices map body coordinates to world coordinates.
#ifndef BASEREACT_MODEL_ROTATION_H_
#define BASEREACT_MODEL_ROTATION_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace basereact {

// Rotation vector (axis * angle, angle in [0, pi]) of R.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);

// Rotation matrix exp([v]x) of the rotation vector v (rad).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& v);

// Roll-pitch-yaw (rad) to matrix: R = Rz(yaw) Ry(pitch) Rx(roll), i.e. rotations about the fixed
// world axes x, then y, then z (the URDF "rpy" convention).
Eigen::Matrix3d RpyToMatrix(const Eigen::Vector3d& rpy);

// Skew-symmetric matrix [v]x with [v]x w = v x w.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

}  // namespace basereact

#endif  // BASEREACT_MODEL_ROTATION_H_
