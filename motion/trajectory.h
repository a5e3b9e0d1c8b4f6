// A solved path as data: per slice the active joint values, the world poses of the objects and
// the TCP positions, plus the switches (name, frame, new parent, slice); for the 3-D viewer
// (viewer/page.h) also every frame that carries shapes with its shapes and per slice its world
// pose, the goal as posed shapes and the action of each phase. Writes JSON atomically
// (core::AtomicFile) and renders a contact sheet: top-down height images of the scene at the key
// slices (the switches and the end) side by side, with every gripper's TCP path drawn as a line,
// as an 8-bit grayscale PNG.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motion/bounds.h"
#include "motion/motion_world.h"

namespace dvr::motion {

struct Trajectory {
  std::string scene;
  double tau = 0.0;                                 // seconds per slice
  int steps_per_phase = 0;
  std::vector<std::string> joints;                  // active joint names
  std::vector<Eigen::VectorXd> q;                   // slice -1 (start) .. T-1
  std::vector<std::string> objects;
  std::vector<std::vector<Eigen::Isometry3d>> object_poses;  // [slice][object]
  std::vector<std::string> grippers;                // TCP frames
  std::vector<std::vector<Eigen::Vector3d>> tcp_positions;    // [slice][gripper]
  struct SwitchEvent {
    std::string name, frame, parent;
    int slice = 0;
  };
  std::vector<SwitchEvent> switches;
  // Every frame with shapes (robot links, objects, static frames such as the table): its kind
  // ("robot", "object" or "static") and its convex shapes (compounds flattened into their parts,
  // named "<shape>/<part>") posed in the frame; body_poses[slice][body] is the frame's world pose.
  struct Body {
    std::string frame;
    std::string kind;
    std::vector<geometry::RasterItem> shapes;
  };
  std::vector<Body> bodies;
  std::vector<std::vector<Eigen::Isometry3d>> body_poses;
  // Set by the caller, empty otherwise: the goal as posed shapes in world coordinates
  // (planning::Domain::goal_shapes) and the action of each phase ("(grasp left b1 m1)").
  std::vector<geometry::RasterItem> goal;
  std::vector<std::string> actions;
  bool feasible = false;
  double cost = 0.0;
  double max_violation = 0.0;
  std::vector<std::string> violations;

  int num_slices() const { return static_cast<int>(q.size()) - 1; }  // without the start
  std::string to_json() const;
  void write_json(const std::string& path) const;
};

// Requires result.problem (any bound level; its slices become the trajectory's slices).
Trajectory make_trajectory(const BoundResult& result, const MotionWorld& world, const std::string& scene_name);

// The pose of `object` at the last slice of `result`'s trajectory in the coordinates of `frame`
// (at the world's home configuration, e.g. the table), or nullopt when the trajectory has no such
// object. For domains' independent goal checks.
std::optional<Eigen::Isometry3d> final_pose(const BoundResult& result, const MotionWorld& world, const std::string& object,
                                            const std::string& frame);

// Contact sheet: one tile per key slice (start, each switch slice, the middle and last slice of
// each contact, the end), `tile` pixels wide over a window fitted to the shapes at the key slices
// and the TCP paths (at least 0.6 m on each side, height : width between 2 : 5 and 3 : 2). TCP
// paths are drawn bright, each active contact's PoA as a dark cross and its force as a dark line
// from it. Written atomically.
void render_contact_sheet(const BoundResult& result, const MotionWorld& world, const std::string& path, int tile = 160);

}  // namespace dvr::motion
