#pragma once
// Rotations for motion curves (design §6): Euler angles in any of the six Tait-Bryan orders a
// BVH joint may use, quaternions kept sign-continuous, and the log/exp map between a
// quaternion and a rotation vector (axis x angle, radians) relative to a reference.
//
// Order convention (BVH): the order string lists the axes as the file lists the channels,
// e.g. "ZXY", and the rotation is R = R_Z(a0) * R_X(a1) * R_Y(a2), angles a0, a1, a2 in that
// order, in degrees.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace warp {

using Quat = Eigen::Quaterniond;
using Vec3 = Eigen::Vector3d;

// True when `order` is a permutation of "XYZ" (upper case).
bool is_euler_order(const std::string& order);

// angles_degrees[k] is the angle about axis order[k].
Quat euler_degrees_to_quat(const std::array<double, 3>& angles_degrees, const std::string& order);

// Euler angles (degrees, in `order`) of q, chosen among all equivalent triples (both
// Tait-Bryan branches, any multiple of 360 on each angle) as the one closest to `previous`,
// so that a curve converted frame by frame never wraps. At gimbal lock (middle angle at
// +-90 degrees) the first angle is kept at its previous value and the third takes the rest.
std::array<double, 3> quat_to_euler_degrees_continuous(const Quat& q, const std::string& order,
                                                       const std::array<double, 3>& previous);
// The same with previous = (0, 0, 0).
std::array<double, 3> quat_to_euler_degrees(const Quat& q, const std::string& order);

// q or -q, whichever is closer to `previous` (positive dot product).
Quat quat_continuous_with(const Quat& q, const Quat& previous);
// Flips signs in place so consecutive quaternions have non-negative dot products.
void make_quat_signs_continuous(std::vector<Quat>& quats);

// Log map: the rotation vector (axis x angle, |v| <= pi) of a unit quaternion, taking the
// shorter of q and -q.
Vec3 quat_to_rotation_vector(const Quat& q);
// Exp map: the unit quaternion of a rotation vector (any length).
Quat rotation_vector_to_quat(const Vec3& v);
// v or v - 2 pi v / |v| (the same rotation), whichever is closer to `previous`, so a curve of
// rotation vectors does not flip where a joint swings past the reference's opposite; v itself
// when |v| < 1e-9.
Vec3 rotation_vector_continuous(const Vec3& v, const Vec3& previous);

// Mean orientation of sign-continuous unit quaternions (normalised sum after aligning every
// sign with the first); the reference joint curves are expressed against.
Quat mean_quat(const std::vector<Quat>& quats);

// Angle in radians of the rotation taking a to b (0 .. pi).
double quat_angle_between(const Quat& a, const Quat& b);

// Curve forms of the conversions above, for n frames at once (motion_curves converts every
// joint's whole curve this way). They give exactly what the per-frame functions give (the same
// arithmetic, in loops without calls that the compiler may vectorise). Both use our own
// polynomial sin/cos/atan2 (libwarp/src/motion/trig_kernels.hpp), within 5e-16 rad of libm's.

// quats[t] = euler_degrees_to_quat({angles[0][t], angles[1][t], angles[2][t]}, order).
void euler_degrees_to_quats(Quat* quats, const std::array<const float*, 3>& angles, std::size_t n,
                            const std::string& order);
// quats[t] = rotation_vector_to_quat((v[0][t], v[1][t], v[2][t])).
void rotation_vectors_to_quats(Quat* quats, const std::array<const float*, 3>& v, std::size_t n);
// vectors[t] = quat_to_rotation_vector(quats[t]).
void quats_to_rotation_vectors(Vec3* vectors, const Quat* quats, std::size_t n);
// e[t] = quat_to_euler_degrees_continuous(quats[t], order, e[t - 1]) with e[-1] = previous;
// angles[k][t] = e[t][k] as float. Returns e[n - 1] (previous when n is 0), the double the next
// frame's continuity starts from.
std::array<double, 3> quats_to_euler_degrees_continuous(const std::array<float*, 3>& angles,
                                                        const Quat* quats, std::size_t n,
                                                        const std::string& order,
                                                        const std::array<double, 3>& previous);

// Fused curve forms for one joint's whole curve, no array of quaternions in between (the same
// results as the steps they replace, bit for bit; tests/test_rotation.cpp checks it). Products
// are Eigen's Quat operator*, in the same order.

// angles as quats_to_euler_degrees_continuous gives them for the quaternions
// turn[t] * (left * rotation_vector_to_quat(v[t])), turn[t] left out when turn is null.
// angles[k] may be v[k] itself: each block of frames is read whole before its angles are written.
std::array<double, 3> rotation_vectors_to_euler_degrees_continuous(const std::array<float*, 3>& angles,
                                                                   const std::array<const float*, 3>& v,
                                                                   std::size_t n, const Quat& left,
                                                                   const Quat* turn, const std::string& order,
                                                                   const std::array<double, 3>& previous);
// quats as euler_degrees_to_quats gives them, then made continuous by make_quat_signs_continuous,
// in one pass; *mean = mean_quat of them (when mean is not null).
void euler_degrees_to_continuous_quats(Quat* quats, Quat* mean, const std::array<const float*, 3>& angles,
                                       std::size_t n, const std::string& order);
// vectors[k][t] = r[t][k] as float, r[t] = rotation_vector_continuous(quat_to_rotation_vector(left *
// quats[t]), r[t - 1]) with r[-1] = previous. Returns r[n - 1] (previous when n is 0).
Vec3 quats_to_rotation_vectors_continuous(const std::array<float*, 3>& vectors, const Quat* quats,
                                          std::size_t n, const Quat& left, const Vec3& previous);

}  // namespace warp
