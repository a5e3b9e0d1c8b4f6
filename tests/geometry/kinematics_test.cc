// Tests of geometry/kinematics: FK of the URDF Panda against an independent modified-DH
// implementation, Jacobians against central finite differences for every joint type, kinematic
// switches, limits, and the allocation-free hot path (counted with a replaced operator new).
#include "geometry/kinematics.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "core/rng.h"
#include "geometry/urdf.h"
#include "tests/testing/test_paths.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Counting replacements of the global allocation functions (whole test binary).
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace dvr::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

JointSpec spec(JointType type, const std::string& name) {
  JointSpec s;
  s.type = type;
  s.name = name;
  return s;
}

std::string panda_path() { return testing::source_dir() + "/domains/assets/panda.urdf"; }

// Modified DH (Craig): T = RotX(alpha) TransX(a) RotZ(theta) TransZ(d), written out by hand.
Eigen::Matrix4d craig(double a, double d, double alpha, double theta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha), ct = std::cos(theta), st = std::sin(theta);
  Eigen::Matrix4d t;
  t << ct, -st, 0.0, a,
       st * ca, ct * ca, -sa, -d * sa,
       st * sa, ct * sa, ca, d * ca,
       0.0, 0.0, 0.0, 1.0;
  return t;
}

// Link frames 1..7, flange (link8), hand and tcp of the Panda from its published DH table.
std::vector<Eigen::Matrix4d> panda_dh(const Eigen::VectorXd& q) {
  const double a[] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const double d[] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const double alpha[] = {0, -kPi / 2, kPi / 2, kPi / 2, -kPi / 2, kPi / 2, kPi / 2, 0};
  std::vector<Eigen::Matrix4d> out;
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 8; ++i) {
    t = t * craig(a[i], d[i], alpha[i], i < 7 ? q[i] : 0.0);
    out.push_back(t);
  }
  const double c = std::cos(-kPi / 4), s = std::sin(-kPi / 4);
  Eigen::Matrix4d hand = Eigen::Matrix4d::Identity();
  hand(0, 0) = c; hand(0, 1) = -s; hand(1, 0) = s; hand(1, 1) = c;
  t = t * hand;
  out.push_back(t);
  Eigen::Matrix4d tcp = Eigen::Matrix4d::Identity();
  tcp(2, 3) = 0.1034;
  out.push_back(t * tcp);
  return out;
}

TEST(KinematicTreeTest, PandaUrdfMatchesModifiedDhOnRandomConfigurations) {
  KinematicTree tree = load_urdf_file(panda_path());
  ASSERT_EQ(tree.num_coordinates(), 8);  // 7 arm joints + one finger (the other mimics it)
  const char* names[] = {"link1", "link2", "link3", "link4", "link5", "link6", "link7", "link8", "hand", "tcp"};
  std::vector<int> frames;
  for (const char* n : names) frames.push_back(tree.frame_index(n));
  core::Rng rng(7);
  const Eigen::VectorXd lo = tree.lower_limits(), hi = tree.upper_limits();
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    Eigen::VectorXd q(8);
    for (int i = 0; i < 8; ++i) q[i] = rng.uniform(lo[i], hi[i]);
    tree.forward(q);
    const auto expected = panda_dh(q);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      worst = std::max(worst, (tree.pose(frames[k]).matrix() - expected[k]).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(KinematicTreeTest, PandaFingersMoveSymmetricallyThroughMimic) {
  KinematicTree tree = load_urdf_file(panda_path());
  Eigen::VectorXd q = tree.neutral_configuration();
  q[7] = 0.03;
  tree.forward(q);
  const Eigen::Isometry3d hand_inv = tree.pose(tree.frame_index("hand")).inverse();
  const Eigen::Vector3d left = hand_inv * tree.pose(tree.frame_index("finger_left")).translation();
  const Eigen::Vector3d right = hand_inv * tree.pose(tree.frame_index("finger_right")).translation();
  EXPECT_NEAR(left.y(), 0.03, 1e-14);
  EXPECT_NEAR(right.y(), -0.03, 1e-14);
  EXPECT_NEAR(left.z(), 0.0584, 1e-14);
}

// A tree exercising every joint type, general axes, origins with rotations and reference rotations.
struct TestTree {
  KinematicTree tree;
  int tip = -1;
  int object = -1;
  int planar = -1;
};

Eigen::Isometry3d make_pose(double x, double y, double z, double rx, double ry, double rz) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() << x, y, z;
  p.linear() = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return p;
}

TestTree all_joint_types() {
  TestTree t;
  KinematicTree& k = t.tree;
  JointSpec planar;
  planar.type = JointType::kPlanar;
  planar.reference_rotation = make_pose(0, 0, 0, 0.3, -0.2, 0.1).linear();
  t.planar = k.add_frame("base", KinematicTree::kRoot, make_pose(0.1, -0.2, 0.3, 0.0, 0.0, 0.4), planar);
  JointSpec rev;
  rev.type = JointType::kRevolute;
  rev.axis = Eigen::Vector3d(0.3, -0.5, 0.8);
  k.add_frame("a", "base", make_pose(0.2, 0.1, 0.05, 0.5, 0.2, -0.3), rev);
  JointSpec pri;
  pri.type = JointType::kPrismatic;
  pri.axis = Eigen::Vector3d(-0.2, 0.9, 0.1);
  k.add_frame("b", "a", make_pose(0.0, 0.3, 0.1, -0.4, 0.0, 0.7), pri);
  JointSpec rx;
  rx.type = JointType::kRevolute;
  rx.axis = Eigen::Vector3d::UnitX();
  k.add_frame("c", "b", make_pose(0.1, 0.0, 0.2, 0.0, 0.3, 0.0), rx);
  JointSpec mimic;
  mimic.type = JointType::kRevolute;
  mimic.axis = -Eigen::Vector3d::UnitY();
  mimic.mimic_joint = "a";
  mimic.mimic_multiplier = -0.7;
  mimic.mimic_offset = 0.2;
  k.add_frame("d", "c", make_pose(0.05, 0.1, 0.0, 0.2, 0.0, 0.0), mimic);
  JointSpec free;
  free.type = JointType::kFree;
  free.reference_rotation = make_pose(0, 0, 0, -0.6, 0.4, 1.2).linear();
  t.object = k.add_frame("object", "d", make_pose(0.0, 0.0, 0.1, 0.0, 0.0, 0.2), free);
  t.tip = k.add_frame("tip", "object", make_pose(0.1, 0.05, -0.02, 0.3, 0.3, 0.3));
  return t;
}

Eigen::Vector3d rotation_difference(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return so3_log(a * b.transpose());  // world-frame rotation taking b to a
}

void check_jacobians_by_finite_differences(KinematicTree& tree, const Eigen::VectorXd& q, int frame) {
  const int n = tree.num_coordinates();
  const Eigen::Vector3d point(0.03, -0.02, 0.05);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 0.5, -0.7).normalized();
  tree.forward(q);
  Eigen::MatrixXd jp(3, n), jr(3, n), ja(3, n), j6(6, n);
  tree.position_jacobian(frame, point, jp);
  tree.rotation_jacobian(frame, jr);
  tree.axis_jacobian(frame, axis, ja);
  tree.frame_jacobian(frame, point, j6);
  // The projected row accumulates: start from known values, add -1.5 direction^T J_p.
  const Eigen::Vector3d direction(0.4, -0.8, 0.3);
  Eigen::MatrixXd projected(2, n);  // row 1 of a column-major matrix: a strided row
  for (int i = 0; i < n; ++i) projected(1, i) = 0.25 * i;
  tree.add_projected_position_jacobian(frame, point, direction, -1.5, projected.row(1));
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    tree.forward(qp);
    const Eigen::Isometry3d pp = tree.pose(frame);
    tree.forward(qm);
    const Eigen::Isometry3d pm = tree.pose(frame);
    const Eigen::Vector3d dp = (pp * point - pm * point) / (2 * h);
    const Eigen::Vector3d dr = rotation_difference(pp.linear(), pm.linear()) / (2 * h);
    const Eigen::Vector3d da = (pp.linear() * axis - pm.linear() * axis) / (2 * h);
    EXPECT_LT((jp.col(i) - dp).norm(), 1e-8) << "position column " << i << " (" << tree.coordinate(i).name << ")";
    EXPECT_LT((jr.col(i) - dr).norm(), 1e-8) << "rotation column " << i << " (" << tree.coordinate(i).name << ")";
    EXPECT_LT((ja.col(i) - da).norm(), 1e-8) << "axis column " << i << " (" << tree.coordinate(i).name << ")";
    const double dd = direction.dot(pp * point - pm * point) / (2 * h);
    EXPECT_NEAR(projected(1, i) - 0.25 * i, -1.5 * dd, 1e-8) << "projected column " << i;
    EXPECT_EQ(j6.col(i).head<3>(), jp.col(i));
    EXPECT_EQ(j6.col(i).tail<3>(), jr.col(i));
  }
}

TEST(KinematicTreeTest, JacobiansMatchFiniteDifferencesForAllJointTypes) {
  TestTree t = all_joint_types();
  ASSERT_EQ(t.tree.num_coordinates(), 3 + 1 + 1 + 1 + 6);
  core::Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(t.tree.num_coordinates());
    for (int i = 0; i < q.size(); ++i) q[i] = rng.uniform(-1.5, 1.5);
    if (trial == 0) q.tail<3>().setZero();              // free joint at w = 0 (series branch)
    if (trial == 1) q.tail<3>() << 1e-7, -2e-7, 1e-7;  // close to it
    check_jacobians_by_finite_differences(t.tree, q, t.tip);
    check_jacobians_by_finite_differences(t.tree, q, t.object);
  }
}

// forward() recomputes only the frames below changed coordinates: after any sequence of partial
// changes (one or two coordinates, a mimicked one, a side branch, nothing at all), every pose and
// Jacobian equals, bit for bit, those of a tree that sweeps the same configuration from scratch.
TEST(KinematicTreeTest, IncrementalForwardMatchesAFullSweepExactly) {
  TestTree walked = all_joint_types();
  const int side = walked.tree.add_frame("side", "base", make_pose(0.3, 0, 0, 0, 0, 0), spec(JointType::kRevolute, "side_joint"));
  walked.tree.add_frame("side_tip", "side", make_pose(0.1, 0.0, 0.2, 0.0, 0.4, 0.0));
  const int n = walked.tree.num_coordinates();
  core::Rng rng(23);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = rng.uniform(-1.0, 1.0);
  const int side_coordinate = walked.tree.frame(side).q_index;
  Eigen::MatrixXd jw(3, n), jf(3, n);
  for (int step = 0; step < 60; ++step) {
    if (step % 7 == 3) {
      // unchanged configuration
    } else if (step % 5 == 0) {
      q[side_coordinate] += 0.1;  // a branch no other frame depends on
    } else {
      for (int k = 0; k < 1 + step % 2; ++k) q[static_cast<int>(rng.uniform(0.0, n - 1e-9))] += rng.uniform(-0.3, 0.3);
    }
    walked.tree.forward(q);
    TestTree fresh = all_joint_types();
    fresh.tree.add_frame("side", "base", make_pose(0.3, 0, 0, 0, 0, 0), spec(JointType::kRevolute, "side_joint"));
    fresh.tree.add_frame("side_tip", "side", make_pose(0.1, 0.0, 0.2, 0.0, 0.4, 0.0));
    fresh.tree.forward(q);
    for (int f = 0; f < walked.tree.num_frames(); ++f) {
      ASSERT_TRUE(walked.tree.pose(f).matrix() == fresh.tree.pose(f).matrix())
          << "step " << step << ", frame " << walked.tree.frame(f).name;
    }
    walked.tree.position_jacobian(walked.tip, Eigen::Vector3d(0.01, 0.02, 0.03), jw);
    fresh.tree.position_jacobian(fresh.tip, Eigen::Vector3d(0.01, 0.02, 0.03), jf);
    ASSERT_TRUE(jw == jf) << "step " << step;  // joint frames and free-joint rates too
  }
}

TEST(KinematicTreeTest, JacobianColumnsOfJointsOutsideThePathAreZero) {
  TestTree t = all_joint_types();
  const int side = t.tree.add_frame("side", "base", make_pose(0.3, 0, 0, 0, 0, 0),
                                    spec(JointType::kRevolute, "side_joint"));
  Eigen::VectorXd q = Eigen::VectorXd::Constant(t.tree.num_coordinates(), 0.3);
  t.tree.forward(q);
  Eigen::MatrixXd j(3, t.tree.num_coordinates());
  t.tree.position_jacobian(t.tip, Eigen::Vector3d::Zero(), j);
  EXPECT_EQ(j.col(t.tree.frame(side).q_index).norm(), 0.0);
  t.tree.position_jacobian(side, Eigen::Vector3d::Zero(), j);
  EXPECT_EQ(j.col(t.tree.frame(t.object).q_index).norm(), 0.0);
  // The projected row leaves the coordinates off the path as they were.
  Eigen::MatrixXd row = Eigen::MatrixXd::Constant(1, t.tree.num_coordinates(), 7.0);
  t.tree.add_projected_position_jacobian(t.tip, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 1), 1.0, row.row(0));
  EXPECT_EQ(row(0, t.tree.frame(side).q_index), 7.0);
  EXPECT_NE(row(0, t.tree.frame(t.object).q_index), 7.0);
}

TEST(KinematicTreeTest, PandaTcpJacobianMatchesFiniteDifferences) {
  KinematicTree tree = load_urdf_file(panda_path());
  Eigen::VectorXd q(8);
  q << 0.1, -0.5, 0.3, -2.0, 0.2, 2.0, -0.5, 0.02;
  check_jacobians_by_finite_differences(tree, q, tree.frame_index("tcp"));
  check_jacobians_by_finite_differences(tree, q, tree.frame_index("finger_right"));
}

TEST(KinematicTreeTest, ForwardAndJacobiansAllocateNothing) {
  KinematicTree tree = load_urdf_file(panda_path());
  TestTree t = all_joint_types();
  Eigen::VectorXd q(8);
  q << 0.1, -0.5, 0.3, -2.0, 0.2, 2.0, -0.5, 0.02;
  Eigen::VectorXd q2 = Eigen::VectorXd::Constant(t.tree.num_coordinates(), 0.4);
  Eigen::MatrixXd j6(6, 8), j3(3, 8), k3(3, q2.size());
  const int tcp = tree.frame_index("tcp");
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) {
    q[0] = 0.01 * i;
    tree.forward(q);
    tree.frame_jacobian(tcp, Eigen::Vector3d::Zero(), j6);
    tree.position_jacobian(tcp, Eigen::Vector3d(0, 0, 0.01), j3);
    tree.axis_jacobian(tcp, Eigen::Vector3d::UnitZ(), j3);
    tree.rotation_jacobian(tcp, j3);
    t.tree.forward(q2);
    t.tree.position_jacobian(t.tip, Eigen::Vector3d(0.1, 0, 0), k3);
    t.tree.add_projected_position_jacobian(t.tip, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::UnitX(), 2.0, k3.row(1));
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // Positive control: the counter does see allocations.
  const long control = g_allocations.load();
  KinematicTree copy = tree;
  copy.forward(q);
  EXPECT_GT(g_allocations.load() - control, 0);
}

TEST(KinematicTreeTest, So3ExpLogAndLeftJacobianAreConsistent) {
  const Eigen::Vector3d w(0.4, -1.1, 0.7);
  const Eigen::Matrix3d r = so3_exp(w);
  EXPECT_LT((r - Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()).norm(), 1e-14);
  EXPECT_LT((so3_log(r) - w).norm(), 1e-12);
  // d/dh exp(w + h e_i) exp(w)^T = [Jl e_i]x at h = 0.
  const double h = 1e-6;
  const Eigen::Matrix3d jl = so3_left_jacobian(w);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
    const Eigen::Vector3d d = so3_log(so3_exp(w + e) * so3_exp(w - e).transpose()) / (2 * h);
    EXPECT_LT((d - jl.col(i)).norm(), 1e-8);
  }
}

void expect_same_world_poses(const std::vector<Eigen::Isometry3d>& a, const KinematicTree& tree) {
  ASSERT_EQ(a.size(), tree.poses().size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT((a[i].matrix() - tree.pose(static_cast<int>(i)).matrix()).cwiseAbs().maxCoeff(), 1e-12)
        << tree.frame(static_cast<int>(i)).name;
  }
}

TEST(KinematicTreeTest, SwitchesKeepWorldPosesAndExposeCoordinates) {
  KinematicTree tree("world");
  UrdfOptions options;
  options.base = make_pose(-0.4, -0.3, 0.6, 0, 0, kPi / 2);
  add_urdf_file(tree, panda_path(), options);
  const int table = tree.add_frame("table", KinematicTree::kRoot, make_pose(0, 0, 0.6, 0, 0, 0));
  const int box = tree.add_frame("box", table, make_pose(0.3, 0.2, 0.03, 0, 0, 0.3));
  const int marker = tree.add_frame("marker", box, make_pose(0.0, 0.0, 0.03, 0.1, 0.2, 0.3));
  const int tcp = tree.frame_index("tcp");
  Eigen::VectorXd q(8);
  q << 0.2, -0.4, 0.1, -2.1, 0.1, 1.9, -0.3, 0.04;
  tree.forward(q);
  const auto before = tree.poses();

  // Grasp: box (with its child marker) becomes a free child of the tcp.
  SwitchResult grasp = tree.switch_frame(box, tcp, JointType::kFree, q);
  EXPECT_EQ(grasp.first_coordinate, 8);
  EXPECT_EQ(grasp.dof, 6);
  EXPECT_EQ(tree.num_coordinates(), 14);
  ASSERT_EQ(q.size(), 14);
  EXPECT_EQ(tree.frame(box).parent, tcp);
  EXPECT_EQ(tree.coordinate(8).name, "box_free/tx");
  expect_same_world_poses(before, tree);
  // The free translation is the box position in the tcp frame.
  EXPECT_LT((q.segment<3>(8) - before[tcp].inverse() * before[box].translation()).norm(), 1e-12);

  // Moving the arm carries the box rigidly.
  q[0] += 0.5;
  tree.forward(q);
  const Eigen::Isometry3d rel_before = before[tcp].inverse() * before[box];
  const Eigen::Isometry3d rel_after = tree.pose(tcp).inverse() * tree.pose(box);
  EXPECT_LT((rel_before.matrix() - rel_after.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  const auto carried = tree.poses();

  // Place: planar joint on the table; the free coordinates are removed, planar ones appended.
  SwitchResult place = tree.switch_frame(box, table, JointType::kPlanar, q);
  EXPECT_EQ(place.removed_first, 8);
  EXPECT_EQ(place.removed_dof, 6);
  EXPECT_EQ(place.first_coordinate, 8);
  EXPECT_EQ(place.dof, 3);
  ASSERT_EQ(q.size(), 11);
  expect_same_world_poses(carried, tree);
  // Planar x, y move the box in the table's x-y plane; yaw turns it about the table's z.
  const Eigen::Vector3d p0 = tree.pose(box).translation();
  const Eigen::Matrix3d r0 = tree.pose(box).linear();
  q[8] += 0.1;
  q[10] += 0.25;
  tree.forward(q);
  EXPECT_LT((tree.pose(box).translation() - (p0 + Eigen::Vector3d(0.1, 0, 0))).norm(), 1e-12);
  EXPECT_LT((tree.pose(box).linear() - Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitZ()) * r0).norm(), 1e-12);
  EXPECT_NEAR(tree.pose(marker).translation().z() - tree.pose(box).translation().z(),
              (carried[marker].translation() - carried[box].translation()).z(), 1e-12);

  // Fixed again, somewhere else: no coordinates left for the box.
  tree.forward(q);
  const auto placed = tree.poses();
  SwitchResult fix = tree.switch_frame(box, KinematicTree::kRoot, JointType::kFixed, q);
  EXPECT_EQ(fix.first_coordinate, -1);
  EXPECT_EQ(tree.num_coordinates(), 8);
  expect_same_world_poses(placed, tree);
}

// set_planar_support: the planar joint's plane moves to the given height above the parent and
// the child's rotation at yaw 0 becomes the given one: pose = parent * (x, y, h) * Rz(yaw) * R.
TEST(KinematicTreeTest, PlanarSupportSetsHeightAndReferenceRotation) {
  KinematicTree tree("world");
  const int shelf = tree.add_frame("shelf", KinematicTree::kRoot, make_pose(0.2, -0.1, 0.8, 0, 0, 0.4));
  const int box = tree.add_frame("box", KinematicTree::kRoot, make_pose(0.5, 0.5, 0.3, 0.2, -0.1, 0.7));
  Eigen::VectorXd q(0);
  tree.switch_frame(box, shelf, JointType::kPlanar, q);
  ASSERT_EQ(q.size(), 3);
  const Eigen::Matrix3d reference(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  tree.set_planar_support(box, 0.05, reference);
  q << 0.1, -0.2, 0.6;
  tree.forward(q);
  const Eigen::Isometry3d parent = tree.pose(shelf);
  const Eigen::Vector3d expected_p = parent * Eigen::Vector3d(0.1, -0.2, 0.05);
  const Eigen::Matrix3d expected_r = parent.linear() * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()) * reference;
  EXPECT_LT((tree.pose(box).translation() - expected_p).norm(), 1e-12);
  EXPECT_LT((tree.pose(box).linear() - expected_r).norm(), 1e-12);
  // Upright: the box's z is the shelf's z whatever the box's rotation before the switch.
  EXPECT_NEAR(tree.pose(box).linear().col(2).dot(parent.linear().col(2)), 1.0, 1e-12);
  EXPECT_THROW(tree.set_planar_support(shelf, 0.0, reference), core::InternalError);  // no planar joint
}

TEST(KinematicTreeTest, SwitchIntoOwnSubtreeIsRejected) {
  TestTree t = all_joint_types();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(t.tree.num_coordinates());
  EXPECT_THROW(t.tree.switch_frame(t.object, t.tip, JointType::kFixed, q), core::InternalError);
  EXPECT_THROW(t.tree.switch_frame(t.object, t.tree.frame_index("d"), JointType::kRevolute, q), core::InternalError);
}

TEST(KinematicTreeTest, SwitchOfAFrameAboveItsNewParentReordersTheSweep) {
  // The box is added before the arm-like chain, so after re-attaching it below the chain the
  // forward sweep must visit it later than its new parent.
  KinematicTree tree;
  const int box = tree.add_frame("box", KinematicTree::kRoot, make_pose(0.5, 0, 0, 0, 0, 0));
  JointSpec rev = spec(JointType::kRevolute, "j");
  const int link = tree.add_frame("link", KinematicTree::kRoot, make_pose(0, 0, 0.2, 0, 0, 0), rev);
  const int tip = tree.add_frame("tip", link, make_pose(0.5, 0, 0, 0, 0, 0));
  Eigen::VectorXd q(1);
  q << 0.0;
  tree.switch_frame(box, tip, JointType::kFree, q);
  q[0] = kPi / 2;
  tree.forward(q);
  EXPECT_LT((tree.pose(box).translation() - Eigen::Vector3d(0.0, 0.5, 0.0)).norm(), 1e-12);
}

TEST(KinematicTreeTest, RecentringAFreeJointKeepsThePose) {
  TestTree t = all_joint_types();
  Eigen::VectorXd q = Eigen::VectorXd::Constant(t.tree.num_coordinates(), 0.7);
  t.tree.forward(q);
  const auto before = t.tree.poses();
  t.tree.recentre_free_joint(t.object, q);
  EXPECT_EQ(q.tail<3>().norm(), 0.0);
  t.tree.forward(q);
  expect_same_world_poses(before, t.tree);
}

TEST(KinematicTreeTest, LimitsAreReportedByName) {
  KinematicTree tree = load_urdf_file(panda_path());
  Eigen::VectorXd q = tree.neutral_configuration();
  EXPECT_FALSE(tree.limit_violation(q));
  EXPECT_NEAR(q[3], -0.0698, 1e-15);  // joint4 excludes 0: clipped to its upper limit
  q[3] = 0.5;
  auto message = tree.limit_violation(q);
  ASSERT_TRUE(message);
  EXPECT_NE(message->find("joint4 = 0.5 is outside [-3.0718, -0.0698]"), std::string::npos) << *message;
  EXPECT_NEAR(tree.velocity_limits()[4], 2.61, 1e-15);
  EXPECT_NEAR(tree.velocity_limits()[7], 0.2, 1e-15);
}

TEST(KinematicTreeTest, BadFramesAreInputErrors) {
  KinematicTree tree;
  tree.add_frame("a", KinematicTree::kRoot, Eigen::Isometry3d::Identity());
  EXPECT_THROW(tree.add_frame("a", KinematicTree::kRoot, Eigen::Isometry3d::Identity()), core::InputError);
  EXPECT_THROW(tree.add_frame("b", "nowhere", Eigen::Isometry3d::Identity()), core::InputError);
  JointSpec zero = spec(JointType::kRevolute, "z");
  zero.axis.setZero();
  EXPECT_THROW(tree.add_frame("c", KinematicTree::kRoot, Eigen::Isometry3d::Identity(), zero), core::InputError);
  JointSpec mimic = spec(JointType::kRevolute, "m");
  mimic.mimic_joint = "missing";
  EXPECT_THROW(tree.add_frame("d", KinematicTree::kRoot, Eigen::Isometry3d::Identity(), mimic), core::InputError);
  EXPECT_THROW(tree.frame_index("zzz"), core::InputError);
}

}  // namespace
}  // namespace dvr::geometry
