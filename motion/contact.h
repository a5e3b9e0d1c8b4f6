// Contacts between two shapes over a time interval, and the contact features of the path
// optimizer (generic: any two frames with shapes, any domain).
//
// A contact is declared in PathSpec::contacts (ContactSpec: frames A and B, a phase interval,
// optionally a planar face of B). For every slice t of its interval the path problem adds 6
// decision variables (motion/path_problem.h contact_variable): the point of application (PoA) p
// in world coordinates (m) and the force f (world, N) that A exerts on B; with
// ContactSpec::force_along_normal 4 (p and the force's magnitude along the face's inward normal).
// A state carries p and f in SliceState::contact (6 per declared contact, motion/feature.h).
//
// Features (c is the index of the contact in PathSpec::contacts; frames are world-tree indices;
// shapes are CollisionShape, i.e. a frame, a prepared shape and its pose in the frame):
//   touch:       negative_distance(A, B) as an equality with target 0 (motion/features.h);
//   PoA on A, B: contact_surface_distance: the signed distance from p to a shape, an inequality
//                with target tol keeps p inside or on the shape within tol;
//   PoA on a face of B: contact_face: the plane row (equality) and four edge rows (<= 0);
//   pushes:      contact_push: -(n_in . f) <= 0, n_in the normal into B at the PoA;
//   normal:      contact_tangential: the two tangential components of f (equality rows);
//   regularisers: contact_force (|f|^2 as sum of squares), difference(contact_force / _point, 2,
//                tau) (accelerations), difference(contact_point_relative(c, frame), 1, tau) (the
//                PoA's sliding velocity relative to a shape's frame).
// Every Jacobian (tree coordinates and contact variables) is checked by finite differences in
// tests/motion/contact_test.cc.
//
// Normals: with a face, n is the face normal (fixed in B's frame). Without one, n is the outward
// normal of B's shape at the point of B nearest to p, expressed in B's frame and treated as locally
// constant: exact on the flat faces of polytopes (boxes, prisms); on curved surfaces the Jacobian
// lacks the curvature term.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "geometry/kinematics.h"
#include "geometry/shape.h"
#include "motion/feature.h"
#include "motion/features.h"

namespace dvr::motion {

// A planar rectangular face in the coordinates of a frame: a centre on the face, the outward unit
// normal, a unit in-plane axis u, and the half extents along u and v = normal x u.
struct ContactFace {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  Eigen::Vector3d u = Eigen::Vector3d::UnitY();
  Eigen::Vector2d half = Eigen::Vector2d::Zero();
  Eigen::Vector3d v() const { return normal.cross(u); }
};

// Side face `index` of a box or prism (geometry::Shape::side_faces) attached at `shape_pose` in
// its frame, as a ContactFace of that frame (u along the edge, v vertical). Throws
// core::InputError for an unknown face index or a shape without side faces.
ContactFace side_face(const geometry::Shape& shape, int index,
                      const Eigen::Isometry3d& shape_pose = Eigen::Isometry3d::Identity());

// A contact between frames A and B over the phase interval [from, to] (to < 0: the end), see the
// header comment. Shapes: the shapes attached to frame A and to frame B (their avoidance rows give
// way inside the interval, motion/collision_policy.h). Optional face: a planar face of B.
struct ContactSpec {
  std::string name;             // defaults to "contact<i>"
  std::string a, b;             // frame names
  double from = 0.0, to = -1.0; // phase times
  std::optional<ContactFace> face;  // in B's frame coordinates
  // A frictionless face contact: the skill adds the tangential rows (contact_tangential), and a
  // solved path's forces are projected onto the face normal (PathProblem::project_normal_forces)
  // before its verdict is checked. Needs `face`.
  bool normal_force_only = false;
  // The force as one magnitude along the face's inward normal, f = lambda n_in with n_in =
  // -(the face normal turned by B's pose) and lambda >= 0 a variable bound: one force variable
  // per slice ("<contact>@<t>/lambda") instead of three, so the force is normal and pushes by
  // construction (no tangential or push rows, no projection). Features still read f in
  // SliceState::contact; the path problem carries the chain rule through lambda and B's rotation.
  // Needs `face`.
  bool force_along_normal = false;
  // m: how deep A may be inside B at the contact's slices (the skill's own rows bound it). The
  // motion between the slice before the contact and its first slice, and between its last slice
  // and the next, is checked (BoundOptions::collision_contact_substeps) down to this depth
  // instead of the collision margin: A comes to the touch there (motion/collision_policy.h).
  double penetration = 0.0;
};

// The single shape of a frame as a CollisionShape (the first when there are several). Throws
// core::InputError when the frame has no shape.
CollisionShape frame_shape(const geometry::KinematicTree& tree, int frame);

// p of contact c (world), 3 rows.
FeaturePtr contact_point(std::string name, int contact);
// f of contact c (world), 3 rows.
FeaturePtr contact_force(std::string name, int contact);
// p of contact c in `frame`'s coordinates, R^T (p - o), 3 rows.
FeaturePtr contact_point_relative(std::string name, int contact, int frame);
// Signed distance from p of contact c to `shape` (1 row; negative inside).
FeaturePtr contact_surface_distance(std::string name, int contact, const CollisionShape& shape);
// p of contact c on `face` of `frame`: row 0 the plane equation normal . (p_local - center);
// rows 1-4 u . e - half_u, -u . e - half_u, v . e - half_v, -v . e - half_v (<= 0 within the
// edges; e = p_local - center), minus `margin` from each edge.
FeaturePtr contact_face(std::string name, int contact, int frame, const ContactFace& face, double margin = 0.0);
// The normal component of f into B, negated: -(n_in . f) (1 row, <= 0 when A pushes B).
// `shape` is B's shape; with a face the normal is the face's, else the shape's at the PoA.
FeaturePtr contact_push(std::string name, int contact, const CollisionShape& shape,
                        const std::optional<ContactFace>& face = std::nullopt);
// The tangential components t1 . f, t2 . f of f (2 rows, equalities zero for a normal force);
// t1, t2 span the plane orthogonal to the normal of contact_push (a face's u and v).
FeaturePtr contact_tangential(std::string name, int contact, const CollisionShape& shape,
                              const std::optional<ContactFace>& face = std::nullopt);

}  // namespace dvr::motion
