// Which candidate collision pairs (motion/collisions.h collision_candidates) get avoidance rows at
// which slice of a path problem. The pair classes are those of motion/collisions.h; per slice:
//   a gripper subtree vs an object: not while that gripper holds the object, nor within the
//   contact window around each grasp / release of it by that gripper;
//   an object vs static shapes: only while a robot holds it, outside the contact window around
//   its pick-up and placement;
//   every other pair: at every slice;
//   and, over a declared contact's interval (motion/contact.h), no row between a shape attached
//   to frame A and a shape attached to frame B of the contact: the contact features take over.
// Between two slices (PathProblem::between_slice_collisions) a pair is checked when it is allowed
// at both slices (at slice t only when the mode changes at t + 1), with the rows' margin; and an
// interval that enters or leaves a declared contact of the pair (its first slice is t + 1, or
// its last is t) is checked down to the contact's allowed penetration instead of the margin: the
// part comes to the touch there, so it may reach the depth the contact allows and no deeper.
// The contact window is max(1, steps_per_phase / 5) slices on either side of the switch slice
// (0 for key-configuration problems with one slice per phase, see motion/bounds.h).
#pragma once

#include <array>
#include <vector>

#include "geometry/kinematics.h"
#include "motion/collisions.h"
#include "motion/timing.h"

namespace dvr::motion {

class CollisionPolicy {
 public:
  // A kinematic switch: the re-attached frame and the first slice of the new mode. Switch i
  // changes mode i into mode i + 1.
  struct SwitchEvent {
    int frame = -1;
    int slice = 0;
  };
  // A declared contact: its frames and slice interval.
  struct ContactWindow {
    int frame_a = -1, frame_b = -1;
    int t_first = 0, t_last = -1;
    double penetration = 0.0;  // m (ContactSpec::penetration)
  };
  // How the motion between slices t and t + 1 is checked for a pair.
  struct BetweenRule {
    bool checked = false;
    // The interval enters or leaves a contact of the pair: its points may come down to
    // -penetration (m) instead of keeping the margin.
    bool contact_end = false;
    double penetration = 0.0;
  };

  CollisionPolicy() = default;
  // `modes`: the tree of every mode (modes.size() == switches.size() + 1). Throws
  // core::InputError for unknown frame names in `spec`.
  CollisionPolicy(const CollisionSpec& spec, const std::vector<const geometry::KinematicTree*>& modes,
                  const std::vector<SwitchEvent>& switches, const Timing& timing,
                  std::vector<ContactWindow> contacts);

  // Whether candidate pair `pair` of `mode` (its candidates `cand`) gets a row at slice t.
  bool allowed(int t, int mode, const CollisionCandidates& cand, int pair) const;
  // The check of candidate pair `pair` of `mode` (slice t's) between slices t and t + 1;
  // `same_mode`: slice t + 1 has that mode too.
  BetweenRule between(int t, bool same_mode, int mode, const CollisionCandidates& cand, int pair) const;

 private:
  // The contact windows of the pair's two frames.
  template <class F>
  void for_each_contact_of(const CollisionCandidates& cand, int pair, F&& f) const;
  // allowed() without the contact windows.
  bool allowed_by_kind(int t, int mode, const CollisionCandidates& cand, int pair) const;

  std::vector<const geometry::KinematicTree*> modes_;
  std::vector<int> robot_roots_, grippers_, objects_;
  // Contact events: (robot, object, slice) grasps / releases and (object, slice) pick-ups and
  // placements, from the switches.
  std::vector<std::array<int, 3>> gripper_events_;
  std::vector<std::array<int, 2>> object_events_;
  int window_ = 1;
  std::vector<ContactWindow> contacts_;
};

}  // namespace dvr::motion
