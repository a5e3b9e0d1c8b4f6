// Tests of geometry/world: the shipped dual-arm table world (layout from the reference, each arm
// reaching only part of the table), planar/free objects, and errors with file and key.
#include "geometry/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/atomic_file.h"
#include "core/rng.h"
#include "tests/testing/test_paths.h"

namespace dvr::geometry {
namespace {

std::string assets() { return testing::source_dir() + "/domains/assets"; }

TEST(WorldTest, DualPandaTableMatchesTheReferenceLayout) {
  World world = load_world(assets() + "/dual_panda_world.yaml");
  KinematicTree& tree = world.tree;
  EXPECT_EQ(world.name, "dual_panda_table");
  ASSERT_EQ(world.robots.size(), 2u);
  EXPECT_EQ(tree.num_coordinates(), 16);
  ASSERT_EQ(world.home.size(), 16);
  EXPECT_DOUBLE_EQ(world.home[3], -2.0);
  EXPECT_DOUBLE_EQ(world.home[11], -2.0);
  tree.forward(world.home);
  const Eigen::Isometry3d& left = tree.pose(tree.frame_index("left_link0"));
  const Eigen::Isometry3d& right = tree.pose(tree.frame_index("right_link0"));
  EXPECT_LT((left.translation() - Eigen::Vector3d(-0.4, -0.3, 0.6)).norm(), 1e-15);
  EXPECT_LT((right.translation() - Eigen::Vector3d(0.4, -0.3, 0.6)).norm(), 1e-15);
  // Turned +90 deg about z: the base x axis points along world +y (across the table).
  EXPECT_LT((left.linear().col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((right.linear().col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // The table top surface is at z = 0.6.
  const Frame& table = tree.frame(tree.frame_index("table"));
  ASSERT_EQ(table.shapes.size(), 1u);
  const Eigen::Isometry3d top = tree.pose(tree.frame_index("table")) * table.shapes[0].pose;
  EXPECT_NEAR(top.translation().z() + 0.5 * table.shapes[0].shape->height(), 0.6, 1e-15);
  EXPECT_EQ(world.objects.size(), 3u);
  // Objects rest on the table top.
  for (int object : world.objects) {
    const Frame& f = tree.frame(object);
    const Eigen::Isometry3d pose = tree.pose(object) * f.shapes.at(0).pose;
    EXPECT_NEAR(pose.translation().z() - 0.5 * f.shapes[0].shape->height(), 0.6, 1e-12) << f.name;
  }
}

TEST(WorldTest, EachArmReachesOnlyPartOfTheTable) {
  World world = load_world(assets() + "/dual_panda_world.yaml");
  KinematicTree& tree = world.tree;
  const int left_tcp = tree.frame_index("left_tcp");
  const int right_tcp = tree.frame_index("right_tcp");
  const Eigen::Vector3d box_right = tree.pose(tree.frame_index("box_right")).translation();
  const Eigen::Vector3d box_left = tree.pose(tree.frame_index("box_left")).translation();
  const Eigen::VectorXd lo = tree.lower_limits(), hi = tree.upper_limits();
  core::Rng rng(3);
  double left_to_box_right = 1e9, right_to_box_left = 1e9, left_to_box_left = 1e9;
  for (int trial = 0; trial < 3000; ++trial) {
    Eigen::VectorXd q(16);
    for (int i = 0; i < 16; ++i) q[i] = rng.uniform(lo[i], hi[i]);
    tree.forward(q);
    left_to_box_right = std::min(left_to_box_right, (tree.pose(left_tcp).translation() - box_right).norm());
    left_to_box_left = std::min(left_to_box_left, (tree.pose(left_tcp).translation() - box_left).norm());
    right_to_box_left = std::min(right_to_box_left, (tree.pose(right_tcp).translation() - box_left).norm());
  }
  // The Panda's reach (shoulder to tcp) is below 1.0 m and the far box is 1.4 m from the base.
  EXPECT_GT(left_to_box_right, 0.3);
  EXPECT_GT(right_to_box_left, 0.3);
  // Sanity of the sampling: the near arm does get close to its own box.
  EXPECT_LT(left_to_box_left, 0.2);
}

TEST(WorldTest, PlanarAndFreeObjectsStartAtTheirPose) {
  const std::string path = testing::scratch_dir() + "/w.yaml";
  core::write_file_atomically(path,
                              "frames:\n"
                              "  - name: table\n"
                              "    pose: {xyz: [0, 0, 0.6]}\n"
                              "objects:\n"
                              "  - name: slider\n"
                              "    parent: table\n"
                              "    joint: planar\n"
                              "    pose: {xyz: [0.3, 0.2, 0.03], rpy: [1.5707963267948966, 0, 0.4]}\n"
                              "  - name: flyer\n"
                              "    joint: free\n"
                              "    pose: {xyz: [0.1, 0.2, 1.0], rpy: [0.1, 0.2, 0.3]}\n"
                              "    shapes: [{name: ball, shape: {type: sphere, radius: 0.05}}]\n");
  World world = load_world(path);
  KinematicTree& tree = world.tree;
  ASSERT_EQ(tree.num_coordinates(), 9);
  EXPECT_EQ(tree.coordinate(0).name, "slider_planar/x");
  EXPECT_EQ(tree.coordinate(3).name, "flyer_free/tx");
  tree.forward(world.home);
  const Eigen::Isometry3d slider = tree.pose(tree.frame_index("slider"));
  EXPECT_LT((slider.translation() - Eigen::Vector3d(0.3, 0.2, 0.63)).norm(), 1e-15);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LT((slider.linear() - expected).norm(), 1e-15);
  EXPECT_LT((tree.pose(tree.frame_index("flyer")).translation() - Eigen::Vector3d(0.1, 0.2, 1.0)).norm(), 1e-15);
  EXPECT_EQ(tree.frame(tree.frame_index("flyer")).shapes.at(0).name, "ball");
}

std::string world_error(const std::string& text) {
  const std::string path = testing::scratch_dir() + "/bad.yaml";
  core::write_file_atomically(path, text);
  try {
    load_world(path);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WorldTest, ErrorsNameFileAndKey) {
  const std::string urdf = assets() + "/panda.urdf";
  std::string e = world_error("objects:\n  - name: a\n    joint: revolute\n");
  EXPECT_NE(e.find("bad.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("objects[0].joint"), std::string::npos) << e;
  e = world_error("objects:\n  - name: a\n    parent: nowhere\n");
  EXPECT_NE(e.find("unknown frame 'nowhere'"), std::string::npos) << e;
  e = world_error("robots:\n  - urdf: " + urdf + "\n    home: [0, 0, 0]\n");
  EXPECT_NE(e.find("robots[0].home"), std::string::npos) << e;
  e = world_error("robots:\n  - urdf: " + urdf + "\n    home: [0, 0, 0, 0, 0, 0, 0, 0]\n");
  EXPECT_NE(e.find("joint4 = 0.000000 is outside"), std::string::npos) << e;
  e = world_error("robots:\n  - urdf: missing.urdf\n");
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  e = world_error("frames:\n  - name: t\n    colour: red\n");
  EXPECT_NE(e.find("colour"), std::string::npos) << e;
  e = world_error("frames:\n  - name: t\n  - name: t\n");
  EXPECT_NE(e.find("duplicate frame name 't'"), std::string::npos) << e;
  EXPECT_NE(e.find("frames[1].name"), std::string::npos) << e;
}

// Found by fuzzing (fuzz/fuzz_world): "{type: box,!size: [...]}" makes a tagged map the key of the
// shape map; yaml-cpp's bad-conversion exception escaped instead of this one-line error.
TEST(WorldTest, NonScalarKeyIsAnInputError) {
  const std::string e = world_error(
      "frames:\n  - name: t\n    shapes:\n      - shape: {type: box,!size: [2.3, 1.24, 0.1]}\n");
  EXPECT_NE(e.find("bad.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("frames[0].shapes[0].shape: expected a plain key, got a "), std::string::npos) << e;
}

// Found by fuzzing (fuzz/fuzz_motion_scene): a URDF path the system cannot look up (a name longer
// than NAME_MAX) escaped as std::filesystem::filesystem_error.
TEST(WorldTest, UrdfPathThatCannotBeLookedUpIsAnInputError) {
  const std::string name(300, 'u');
  const std::string e = world_error("robots:\n  - urdf: " + name + "\n");
  // (world_error's folder is a fresh scratch folder: compare around it.)
  EXPECT_NE(e.find("/bad.yaml:2: robots[0].urdf: URDF file '/"), std::string::npos) << e;
  const std::string tail = "/" + name + "' cannot be looked up (File name too long)";
  ASSERT_GE(e.size(), tail.size()) << e;
  EXPECT_EQ(e.substr(e.size() - tail.size()), tail);
}

TEST(WorldTest, ParseJointValues) {
  EXPECT_EQ(parse_joint_values("1, -2.5,3e-1"), Eigen::Vector3d(1, -2.5, 0.3));
  EXPECT_EQ(parse_joint_values("").size(), 0);
  EXPECT_THROW(parse_joint_values("1,,2"), core::InputError);
  EXPECT_THROW(parse_joint_values("1,x"), core::InputError);
}

}  // namespace
}  // namespace dvr::geometry
