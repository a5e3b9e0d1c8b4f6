#include "motion/skills.h"

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace dvr::motion {

using solvers::RowType;

namespace {

core::InputLocation key(const std::string& k) { return {"", 0, 0, k}; }

// Selects some rows of a feature (a z-row equality out of a 3-vector, for example).
class SelectFeature final : public Feature {
 public:
  SelectFeature(FeaturePtr base, std::vector<int> rows) : base_(std::move(base)), rows_(std::move(rows)) {
    y_.resize(base_->dim());
  }
  std::string name() const override { return base_->name(); }
  int dim() const override { return static_cast<int>(rows_.size()); }
  int num_states() const override { return base_->num_states(); }
  std::string row_name(int row) const override { return base_->row_name(rows_[static_cast<std::size_t>(row)]); }
  void dependencies(const SliceState& state, int s, int row, std::vector<int>& coords) const override {
    base_->dependencies(state, s, rows_[static_cast<std::size_t>(row)], coords);
  }
  void reserve(int n) override {
    base_->reserve(n);
    for (int i = 0; i < base_->num_states(); ++i) full_.emplace_back();
  }
  void evaluate(SliceState* const* states, double* y, Eigen::MatrixXd* const* J) override {
    const int ns = base_->num_states();
    if (J) {
      ptrs_.resize(static_cast<std::size_t>(ns));  // no-op after the first call
      full_.resize(static_cast<std::size_t>(ns));
      for (int i = 0; i < ns; ++i) {
        Eigen::MatrixXd& f = full_[static_cast<std::size_t>(i)];
        if (f.rows() != base_->dim() || f.cols() != states[i]->num_coordinates()) {
          f.resize(base_->dim(), states[i]->num_coordinates());
        }
        f.setZero();
        ptrs_[static_cast<std::size_t>(i)] = &f;
      }
    }
    base_->evaluate(states, y_.data(), J ? ptrs_.data() : nullptr);
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      y[r] = y_[rows_[r]];
      if (J) {
        for (int i = 0; i < ns; ++i) J[i]->row(static_cast<long>(r)) = full_[static_cast<std::size_t>(i)].row(rows_[r]);
      }
    }
  }

 private:
  FeaturePtr base_;
  std::vector<int> rows_;
  Eigen::VectorXd y_;
  std::vector<Eigen::MatrixXd> full_;
  std::vector<Eigen::MatrixXd*> ptrs_;
};

Eigen::Vector3d unit(int axis, double sign) { return sign * Eigen::Vector3d::Unit(axis); }

// A free-joint switch of `object` to the gripper's `tcp` at `time`, initialized with the TCP at
// `tcp_position` in object coordinates, its z and y axes along `tcp_z` and `tcp_y` (object axes).
void add_gripper_switch(PathSpec& spec, const std::string& name, double time, const std::string& object,
                        const std::string& tcp, const Eigen::Vector3d& tcp_z, const Eigen::Vector3d& tcp_y,
                        const Eigen::Vector3d& tcp_position) {
  Switch sw;
  sw.name = name;
  sw.time = time;
  sw.frame = object;
  sw.parent = tcp;
  sw.type = geometry::JointType::kFree;
  Eigen::Isometry3d tcp_pose = Eigen::Isometry3d::Identity();
  tcp_pose.linear().col(2) = tcp_z;
  tcp_pose.linear().col(1) = tcp_y;
  tcp_pose.linear().col(0) = tcp_y.cross(tcp_z);
  tcp_pose.translation() = tcp_position;
  sw.initial = tcp_pose.inverse(Eigen::Isometry);
  spec.switches.push_back(sw);
}

}  // namespace

const RobotInfo& MotionWorld::robot(const std::string& name) const {
  for (const RobotInfo& r : robots) {
    if (r.name == name) return r;
  }
  throw core::InputError(key("robot"), "unknown robot '" + name + "'");
}

Eigen::Vector3d MotionWorld::object_size(const std::string& object) const {
  const geometry::Frame& f = world.tree.frame(world.tree.frame_index(object));
  if (f.shapes.empty()) throw core::InputError(key("object"), "object '" + object + "' has no shape");
  const geometry::Aabb box = f.shapes.front().shape->local_aabb();
  return box.hi - box.lo;
}

double MotionWorld::object_bottom(const std::string& object) const {
  const geometry::Frame& f = world.tree.frame(world.tree.frame_index(object));
  if (f.shapes.empty()) throw core::InputError(key("object"), "object '" + object + "' has no shape");
  double lo = std::numeric_limits<double>::infinity();
  for (const geometry::AttachedShape& s : f.shapes) lo = std::min(lo, s.shape->aabb(s.pose).lo.z());
  return lo;
}

MotionWorld make_motion_world(geometry::World world) {
  MotionWorld mw;
  for (const geometry::UrdfRobot& r : world.robots) {
    RobotInfo info;
    info.name = r.prefix;
    if (!info.name.empty() && info.name.back() == '_') info.name.pop_back();
    info.base = r.prefix + "link0";
    info.hand = r.prefix + "hand";
    info.tcp = r.prefix + "tcp";
    for (int j = 1; j <= 7; ++j) info.joints.push_back(r.prefix + "joint" + std::to_string(j));
    for (const std::string& f : {info.base, info.hand, info.tcp}) world.tree.frame_index(f);
    mw.robots.push_back(std::move(info));
  }
  for (int o : world.objects) mw.objects.push_back(world.tree.frame(o).name);
  mw.world = std::move(world);
  return mw;
}

PathSpec base_spec(const MotionWorld& world, bool collisions) {
  PathSpec spec;
  spec.tree = world.world.tree;
  spec.start = world.world.home;
  for (const RobotInfo& r : world.robots) {
    spec.active.insert(spec.active.end(), r.joints.begin(), r.joints.end());
    spec.collisions.robot_roots.push_back(r.base);
    spec.collisions.grippers.push_back(r.hand);
  }
  spec.collisions.objects = world.objects;
  spec.collisions.enabled = collisions;
  return spec;
}

void top_grasp(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object,
               int mode, double time) {
  if (mode < 1 || mode > 4) throw core::InputError(key("mode"), core::expected_got("a grasp mode 1..4", std::to_string(mode)));
  const RobotInfo& r = world.robot(robot);
  const int tcp = spec.frame(r.tcp), obj = spec.frame(object);
  const Eigen::Vector3d size = world.object_size(object);
  const int a = mode <= 2 ? 0 : 1;  // closing axis of the object
  const int b = 1 - a;
  const double sign = (mode % 2 == 1) ? 1.0 : -1.0;
  const std::string tag = "grasp(" + robot + "," + object + "," + std::to_string(mode) + ")";

  // Initial guess: the object below the TCP as the grasp asks (TCP axes in object coordinates).
  add_gripper_switch(spec, "grasp_" + robot + "_" + object, time, object, r.tcp, -Eigen::Vector3d::UnitZ(),
                     unit(a, sign), Eigen::Vector3d(0.0, 0.0, 0.5 * size.z() - kGraspDepth));

  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  spec.add(tag + ".down_x", axis_alignment(tag + ".down_x", tcp, Eigen::Vector3d::UnitX(), obj, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down_y", axis_alignment(tag + ".down_y", tcp, Eigen::Vector3d::UnitY(), obj, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down", axis_alignment(tag + ".down", tcp, z, obj, z), time, time, RowType::kInequality, 1.0,
           Eigen::VectorXd::Constant(1, -0.5));
  spec.add(tag + ".axis", axis_alignment(tag + ".axis", tcp, Eigen::Vector3d::UnitY(), obj, Eigen::Vector3d::Unit(b)),
           time, time, RowType::kEquality);
  // sign * dot >= 0.5  <=>  -(sign * dot - 0.5) <= 0.
  spec.add(tag + ".side", axis_alignment(tag + ".side", tcp, Eigen::Vector3d::UnitY(), obj, Eigen::Vector3d::Unit(a)),
           time, time, RowType::kInequality, -sign, Eigen::VectorXd::Constant(1, 0.5 * sign));
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  half[a] = 0.005;
  half[b] = std::max(0.0, 0.5 * size[b] - kGraspFaceMargin);
  spec.add(tag + ".on_top", inside_box(tag + ".on_top", tcp, Eigen::Vector3d::Zero(), obj, Eigen::Vector3d::Zero(), half,
                                      0.0, {0, 1}),
           time, time, RowType::kInequality);
  spec.add(tag + ".depth",
           std::make_shared<SelectFeature>(relative_position(tag + ".depth", tcp, obj), std::vector<int>{2}), time,
           time, RowType::kEquality, 1.0, Eigen::VectorXd::Constant(1, 0.5 * size.z() - kGraspDepth));
  if (size[a] > kMaxGraspWidth) {
    spec.add(tag + ".width", constant(tag + ".width", size[a] - kMaxGraspWidth), time, time, RowType::kInequality);
  }
}

void place_on(PathSpec& spec, const MotionWorld& world, const std::string& object, const Region& region, double time,
              double margin) {
  const int obj = spec.frame(object), surface = spec.frame(region.surface);
  Switch sw;
  sw.name = "place_" + object;
  sw.time = time;
  sw.frame = object;
  sw.parent = region.surface;
  sw.type = geometry::JointType::kPlanar;
  sw.planar_height = -world.object_bottom(object);  // bottom on the surface plane, upright
  spec.switches.push_back(sw);
  const std::string tag = "place(" + object + "," + region.surface + ")";
  spec.add(tag, above_region(tag, obj, surface, region.center, region.half, margin), time, time, RowType::kInequality);
}

void handover(PathSpec& spec, const MotionWorld& world, const std::string& robot, const std::string& object, int mode,
              double time) {
  if (mode < 1 || mode > 4) throw core::InputError(key("mode"), core::expected_got("a grasp mode 1..4", std::to_string(mode)));
  const RobotInfo& r = world.robot(robot);
  const int tcp = spec.frame(r.tcp), obj = spec.frame(object);
  const Eigen::Vector3d size = world.object_size(object);
  const int a = mode <= 2 ? 0 : 1;  // approach axis
  const int b = 1 - a;              // closing axis
  const double sign = (mode % 2 == 1) ? 1.0 : -1.0;
  const std::string tag = "handover(" + robot + "," + object + "," + std::to_string(mode) + ")";

  add_gripper_switch(spec, "handover_" + robot + "_" + object, time, object, r.tcp, unit(a, sign),
                     Eigen::Vector3d::Unit(b), Eigen::Vector3d(0.0, 0.0, -0.25 * size.z()));

  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  spec.add(tag + ".level", axis_alignment(tag + ".level", tcp, z, obj, z), time, time, RowType::kEquality);
  spec.add(tag + ".approach_b", axis_alignment(tag + ".approach_b", tcp, z, obj, Eigen::Vector3d::Unit(b)), time, time,
           RowType::kEquality);
  spec.add(tag + ".approach", axis_alignment(tag + ".approach", tcp, z, obj, Eigen::Vector3d::Unit(a)), time, time,
           RowType::kInequality, -sign, Eigen::VectorXd::Constant(1, 0.5 * sign));
  spec.add(tag + ".closing", axis_alignment(tag + ".closing", tcp, Eigen::Vector3d::UnitY(), obj, z), time, time,
           RowType::kEquality);
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half(0.005, 0.005, 0.0);
  // Lower part of the object: from kGraspFaceMargin above the bottom to 0.07 m below the top.
  const double lo = -0.5 * size.z() + kGraspFaceMargin, hi = 0.5 * size.z() - 0.07;
  center.z() = 0.5 * (lo + hi);
  half.z() = std::max(0.0, 0.5 * (hi - lo));
  spec.add(tag + ".where", inside_box(tag + ".where", tcp, Eigen::Vector3d::Zero(), obj, center, half, 0.0), time, time,
           RowType::kInequality);
  if (size[b] > kMaxGraspWidth) {
    spec.add(tag + ".width", constant(tag + ".width", size[b] - kMaxGraspWidth), time, time, RowType::kInequality);
  }
}

void reach(PathSpec& spec, const MotionWorld& world, const std::string& robot, const Eigen::Vector3d& position,
           double time) {
  const RobotInfo& r = world.robot(robot);
  const int tcp = spec.frame(r.tcp);
  const std::string tag = "reach(" + robot + ")";
  spec.add(tag + ".pos", frame_position(tag + ".pos", tcp), time, time, RowType::kEquality, 1.0, position);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  spec.add(tag + ".down_x", axis_alignment(tag + ".down_x", tcp, Eigen::Vector3d::UnitX(), 0, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down_y", axis_alignment(tag + ".down_y", tcp, Eigen::Vector3d::UnitY(), 0, z), time, time,
           RowType::kEquality);
  spec.add(tag + ".down", axis_alignment(tag + ".down", tcp, z, 0, z), time, time, RowType::kInequality, 1.0,
           Eigen::VectorXd::Constant(1, -0.5));
}

}  // namespace dvr::motion
