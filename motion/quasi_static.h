// Quasi-static planar motion of an object pushed across a support (the contact model of force-based
// sequential manipulation planning): at every slice the object's twist is proportional to the net
// wrench of its contacts,
//   mu [v; w] = k M^-1 [F; T],   F = sum_c f_c,   T = sum_c (p_c - x) x f_c,
// with v the velocity of the object's centre x (finite difference of two slices over tau), w its
// angular velocity, f_c and p_c the force and point of application of every declared contact c
// whose B frame is the object (motion/contact.h: the force that A exerts on B), M = diag(m I, I_w)
// (mass, and the world inertia tensor R I_body R^T). Signs: the object moves along the force it
// receives. (Written with the object's reaction on the pusher, -F, this is the form
// mu [v; w] + k M^-1 [F; T] = 0.) Without a contact in force (outside every contact interval the
// contact variables are zero constants) the object stays at rest.
//
// The feature has 6 rows mu [v; w] - k M^-1 [F; T] (units m/s and rad/s times mu) and reads two
// states (slices t - 1 and t; contacts at slice t). The planar object's equations are rows 0, 1
// (vx, vy) and 5 (wz), equalities; rows 2-4 (vz, wx, wy) are zero motions of a planar joint and
// penalize vertical forces and tilting torques as sums of squares (planar_rows / support_rows).
// Angular velocity: w = log(R_t R_{t-1}^T) / tau, its Jacobian (J_rot(t) - J_rot(t-1)) / tau,
// exact for rotations about a common axis (any planar joint), first order otherwise.
//
// Constants (domains choose them, e.g. domains/pushing/planner.yaml): mu (friction-like
// coefficient, default 1), k (default 1), the mass and the body inertia from the shape's volume
// and a density (quasi_static_body).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/shape.h"
#include "motion/feature.h"

namespace dvr::motion {

struct QuasiStaticBody {
  double mass = 1.0;                                 // kg
  Eigen::Vector3d inertia = Eigen::Vector3d::Ones();  // body-frame principal moments, kg m^2
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   // the centre x in the object frame, m
};

struct QuasiStaticConstants {
  double mu = 1.0;
  double k = 1.0;
  double density = 500.0;  // kg / m^3 (quasi_static_body)
  // Throws core::InputError (key quasi_static.<name>) for non-positive or non-finite values.
  void validate() const;
};

// Mass and principal moments of a uniform solid `shape` of `density` at `shape_pose` in the
// object frame: the mass from the shape's volume, the centre at the footprint's centroid (mid
// height), the moments from the footprint polygon (exact for boxes and prisms, 64 sides for round
// shapes) about the shape's axes through the centre, treated as principal (exact for boxes and
// symmetric prisms; only the vertical moment enters the planar equations).
// Throws core::InputError for shapes without a volume.
QuasiStaticBody quasi_static_body(const geometry::Shape& shape, double density,
                                  const Eigen::Isometry3d& shape_pose = Eigen::Isometry3d::Identity());

// The 6 rows above for `frame` and the contacts `contacts` (indices into PathSpec::contacts whose
// B frame is `frame`). tau: seconds per slice.
FeaturePtr quasi_static(std::string name, int frame, std::vector<int> contacts, const QuasiStaticBody& body,
                        const QuasiStaticConstants& constants, double tau);

// The object's twist alone, mu = 1 and no contacts: the 6 rows [v; w] (m/s, rad/s) of `frame`'s
// centre between slices t - 1 and t, e.g. for speed limits on planar_rows().
FeaturePtr planar_twist(std::string name, int frame, const QuasiStaticBody& body, double tau);

// Row indices of the planar equations (equalities) and of the support rows (sums of squares).
inline std::vector<int> planar_rows() { return {0, 1, 5}; }
inline std::vector<int> support_rows() { return {2, 3, 4}; }

}  // namespace dvr::motion
