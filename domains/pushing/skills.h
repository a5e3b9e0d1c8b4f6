// Pushing skills built from motion features, contacts and switches (one Panda arm, a hook):
//   grasp_tool: a fixed grasp on the hook's handle (the shaft's near end), hand pointing down, the
//               fingers closing across the shaft; the hook re-attached to the TCP;
//   push:       a contact of one hook part with one side face of an object over the second part
//               of a phase (motion/contact.h features: touch, PoA on the part and on the face,
//               normal pushing force, regularisers); the object slides quasi-statically on the
//               table (motion/quasi_static.h) from its first push on;
//   at_goal:    the object's origin at the goal (x, y) and its yaw at the goal yaw (table frame).
// The tool is a frame with two child frames `<tool>_shaft` and `<tool>_blade`, each with one box
// (the PDDL parts hook_shaft and hook_blade), see docs/planning_scenes.md, "Pushing scenes".
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "motion/motion_world.h"
#include "motion/quasi_static.h"

namespace dvr::domains::pushing {

// Tunable constants of the pushing skills (a scene's optional `physics:` key sets the model's).
struct PushSettings {
  motion::QuasiStaticConstants physics;  // mu, k, density
  double contact_start = 0.5;  // a push's contact starts this far into its phase (phase units)
  double poa_tolerance = 1e-3;  // m: the PoA may lie this far outside the hook part's surface
  bool touch_equality = false;  // touch as d = 0 (else the PoA rows, see push())
  double penetration = 2e-3;    // m: the part may sink this far into the object (not touch_equality)
  // The object's sliding joint starts at its first push's phase start (else at the contact's).
  bool slide_from_phase_start = false;
  double face_margin = 5e-3;   // m: the PoA this far inside the face's side edges
  double force_weight = 0.1;   // sum-of-squares scale of |f|
  double force_acc_weight = 1e-4;  // of the force's acceleration (N / s^2)
  double poa_acc_weight = 1e-3;    // of the PoA's acceleration (m / s^2)
  double sliding_weight = 1e-2;    // of the PoA's velocity relative to the object (m / s)
  // Scale of the tangential-force rows: the feasibility tolerance on rows (1e-3) then bounds the
  // tangential force by 1e-3 / tangential_scale N.
  double tangential_scale = 1.0;
  // The force as one magnitude lambda >= 0 along the face's inward normal
  // (motion::ContactSpec::force_along_normal): normal and pushing by construction, with no
  // tangential or push rows. Off: three force components, the tangential rows (to the rows'
  // tolerance) and a projection of the solution onto the normal.
  bool force_along_normal = true;
  // Speed limits of a pushed object while it slides (table axes, per slice): |vx|, |vy| <=
  // max_speed (m/s) and |wz| <= max_turn_rate (rad/s). The quasi-static model holds for slow
  // pushes only, and without a limit a large force moves the object between two slices by
  // any amount (centimetres and radians per slice), where the contact rows, checked at the
  // slices only, no longer describe a push. At 0.5 m/s and 3 rad/s a push (its contact over
  // the second half of its phase: 6 slices of 0.1 s at contact_start 0.5 and 10 slices per
  // phase) moves the object by at most 30 cm along each axis and 1.8 rad, 5 cm and 0.3 rad per
  // slice. (At 0.3 m/s and 2 rad/s Ipopt found none of the one-push paths of prism_one_push.)
  double max_speed = 0.5;
  double max_turn_rate = 3.0;
  // Second derivatives of the constraint rows (PathSpec::constraint_curvature) and of the
  // collision rows (CollisionSpec::curvature) for Ipopt.
  bool constraint_curvature = true;
  bool collision_curvature = true;
  // ... and of a push's distance rows (touch, PoA on the part), which are not smooth at the
  // shapes' edges (Objective::curvature).
  bool contact_curvature = true;
  // Throws core::InputError naming the key for out-of-range values.
  void validate() const;
};

// The grasp of the tool (TCP in the tool frame, m): on the shaft's axis `grip` from its near end.
constexpr double kGrip = 0.03;

// How a scene's tool is named.
struct ToolFrames {
  std::string tool, shaft, blade;
  explicit ToolFrames(const std::string& name = "hook") : tool(name), shaft(name + "_shaft"), blade(name + "_blade") {}
};

// Fixed grasp of the tool at `time`: a free switch of the tool to the TCP and equality rows that
// fix the relative pose (TCP at the grip point in the shaft's centre, TCP z = -tool z, TCP y =
// tool x). The shaft lies along the tool frame's y axis from its origin.
void grasp_tool(motion::PathSpec& spec, const motion::MotionWorld& world, const ToolFrames& tool, double time);

// Book-keeping of the pushes of one plan: contacts declared so far per object, and the time of
// each object's first push (its moving switch).
struct PushLog {
  std::map<std::string, std::vector<int>> contacts;
  std::map<std::string, double> first_push;
};

// Push of `object`'s side face `face` (0-based, geometry::Shape::side_faces order) with `part`
// (a frame with one shape) over the phase ending at `time`: a contact from time - 1 +
// contact_start to `time`; on the object's first push a moving planar switch on the table at the
// start of the phase (time - 1).
void push(motion::PathSpec& spec, const motion::MotionWorld& world, const std::string& part, const std::string& object,
          int face, double time, const PushSettings& settings, PushLog& log);

// The quasi-static rows of every pushed object from its first push to the end (after all pushes
// are declared): planar rows as equalities, support rows as sums of squares.
void add_quasi_static(motion::PathSpec& spec, const PushSettings& settings, const PushLog& log);

// Object at the goal pose (x, y, yaw in table coordinates) at `time`: 2 position rows and 1 yaw
// row (equalities), and the object's x axis within 90 deg of the goal's (inequality).
void at_goal(motion::PathSpec& spec, const motion::MotionWorld& world, const std::string& object,
             const Eigen::Vector3d& goal, double time);

// A necessary condition for pushing `object` to `goal` (no NLP): when the object must move, the
// hook touches it at the goal at the end of its last push, so the goal's distance from the
// shoulder is at most the arm's TCP reach + the tool's extent from the grip point + the object's
// bounding radius. Returns by how much it is farther (m; <= 0 when not excluded).
double goal_reach_shortfall(const motion::MotionWorld& world, const ToolFrames& tool, const std::string& object,
                            const Eigen::Vector3d& goal);

}  // namespace dvr::domains::pushing
