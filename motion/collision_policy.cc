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

template <class F>
void CollisionPolicy::for_each_contact_of(const CollisionCandidates& cand, int pair, F&& f) const {
  const CollisionCandidates::Pair& p = cand.pairs[static_cast<std::size_t>(pair)];
  const int fa = cand.shapes[static_cast<std::size_t>(p.a)].frame;
  const int fb = cand.shapes[static_cast<std::size_t>(p.b)].frame;
  for (const ContactWindow& c : contacts_) {
    if ((fa == c.frame_a && fb == c.frame_b) || (fa == c.frame_b && fb == c.frame_a)) f(c);
  }
}

bool CollisionPolicy::allowed(int t, int mode, const CollisionCandidates& cand, int pair) const {
  bool in_contact = false;
  for_each_contact_of(cand, pair,
                      [&](const ContactWindow& c) { in_contact = in_contact || (t >= c.t_first && t <= c.t_last); });
  return !in_contact && allowed_by_kind(t, mode, cand, pair);
}

CollisionPolicy::BetweenRule CollisionPolicy::between(int t, bool same_mode, int mode, const CollisionCandidates& cand,
                                                      int pair) const {
  BetweenRule rule;
  bool inside = false;  // in one contact at both slices: its features hold the pair
  for_each_contact_of(cand, pair, [&](const ContactWindow& c) {
    const bool at_t = t >= c.t_first && t <= c.t_last, at_next = t + 1 >= c.t_first && t + 1 <= c.t_last;
    if (at_t && at_next) inside = true;
    if (at_t != at_next) {
      rule.contact_end = true;
      rule.penetration = std::max(rule.penetration, c.penetration);
    }
  });
  if (inside || !allowed_by_kind(t, mode, cand, pair)) return rule;
  // When the mode changes at t + 1 the check reads slice t's mode, so slice t's rules decide.
  if (same_mode && !allowed_by_kind(t + 1, mode, cand, pair)) return rule;
  rule.checked = true;
  return rule;
}

bool CollisionPolicy::allowed_by_kind(int t, int mode, const CollisionCandidates& cand, int pair) const {
  const CollisionCandidates::Pair& p = cand.pairs[static_cast<std::size_t>(pair)];
  const geometry::KinematicTree& tree = *modes_[static_cast<std::size_t>(mode)];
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
