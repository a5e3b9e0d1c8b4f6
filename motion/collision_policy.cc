#include "motion/collision_policy.h"

#include <algorithm>
#include <cstdlib>

namespace dvr::motion {

CollisionPolicy::CollisionPolicy(const CollisionSpec& spec, const std::vector<const geometry::KinematicTree*>& modes,
                                 const std::vector<SwitchEvent>& switches, const Timing& timing,
                                 std::vector<ContactWindow> contacts)
    : modes_(modes), contacts_(std::move(contacts)) {
  const geometry::KinematicTree& t0 = *modes_.front();
  for (const std::string& n : spec.robot_roots) robot_roots_.push_back(t0.frame_index(n));
  for (const std::string& n : spec.grippers) grippers_.push_back(t0.frame_index(n));
  for (const std::string& n : spec.objects) objects_.push_back(t0.frame_index(n));
  for (std::size_t i = 0; i < switches.size(); ++i) {
    const SwitchEvent& sw = switches[i];
    const auto o = std::find(objects_.begin(), objects_.end(), sw.frame);
    if (o == objects_.end()) continue;
    const int object = static_cast<int>(o - objects_.begin());
    object_events_.push_back({object, sw.slice});
    for (std::size_t r = 0; r < grippers_.size(); ++r) {
      const bool held_before = modes_[i]->is_ancestor(grippers_[r], sw.frame);
      const bool held_after = modes_[i + 1]->is_ancestor(grippers_[r], sw.frame);
      if (held_before || held_after) gripper_events_.push_back({static_cast<int>(r), object, sw.slice});
    }
  }
  // Key-configuration problems (one slice per phase) exclude the event slice only: the next key
  // is a whole phase later, outside every path window, so their rows stay a subset of the path's.
  window_ = timing.steps_per_phase == 1 ? 0 : std::max(1, timing.steps_per_phase / 5);
}

bool CollisionPolicy::allowed(int t, int mode, const CollisionCandidates& cand, int pair) const {
  const CollisionCandidates::Pair& p = cand.pairs[static_cast<std::size_t>(pair)];
  const geometry::KinematicTree& tree = *modes_[static_cast<std::size_t>(mode)];
  const int fa = cand.shapes[static_cast<std::size_t>(p.a)].frame;
  const int fb = cand.shapes[static_cast<std::size_t>(p.b)].frame;
  for (const ContactWindow& c : contacts_) {
    const bool same = (fa == c.frame_a && fb == c.frame_b) || (fa == c.frame_b && fb == c.frame_a);
    if (same && t >= c.t_first && t <= c.t_last) return false;  // in contact
  }
  if (p.kind == PairKind::kGripperObject) {
    if (tree.is_ancestor(grippers_[static_cast<std::size_t>(p.robot)], objects_[static_cast<std::size_t>(p.object)])) {
      return false;  // held by this gripper
    }
    for (const auto& [r, o, s] : gripper_events_) {
      if (r == p.robot && o == p.object && std::abs(t - s) <= window_) return false;
    }
  } else if (p.kind == PairKind::kObjectStatic) {
    bool held = false;
    for (int root : robot_roots_) held = held || tree.is_ancestor(root, objects_[static_cast<std::size_t>(p.object)]);
    if (!held) return false;  // at rest on a surface
    for (const auto& [o, s] : object_events_) {
      if (o == p.object && std::abs(t - s) <= window_) return false;
    }
  }
  return true;
}

}  // namespace dvr::motion
