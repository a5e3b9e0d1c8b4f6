// Tests of geometry/urdf: the shipped Panda model (structure, capsules from the reference table),
// prefixes and base poses, mimic joints, and clear errors naming file, line and element.
#include "geometry/urdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/atomic_file.h"
#include "tests/testing/test_paths.h"

namespace dvr::geometry {
namespace {

std::string panda_path() { return testing::source_dir() + "/domains/assets/panda.urdf"; }

std::string robot(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "</robot>\n";
}

const char* const kTwoLinks =
    "  <link name=\"a\"/>\n"
    "  <link name=\"b\"/>\n";

// Loads `xml` and returns the InputError's what() (or "" when it loads).
std::string error_of(const std::string& xml) {
  KinematicTree tree;
  try {
    add_urdf_string(tree, xml, "test.urdf");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(UrdfTest, PandaHasArmHandFingersAndTcp) {
  UrdfRobot info;
  KinematicTree tree = load_urdf_file(panda_path(), &info);
  EXPECT_EQ(info.name, "panda");
  EXPECT_EQ(tree.num_frames(), 1 + 13);  // world, link0..link8, hand, tcp, two fingers
  ASSERT_EQ(tree.num_coordinates(), 8);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(tree.coordinate(i).name, "joint" + std::to_string(i + 1));
  EXPECT_EQ(tree.coordinate(7).name, "finger_joint1");
  EXPECT_EQ(tree.frame(tree.frame_index("finger_right")).mimic_source, 7);
  EXPECT_EQ(tree.frame(tree.frame_index("tcp")).parent, tree.frame_index("hand"));
  EXPECT_NEAR(tree.coordinate(5).upper, 3.7525, 1e-15);
  EXPECT_NEAR(tree.coordinate(1).lower, -1.7628, 1e-15);
}

// Endpoints of a capsule shape in its frame.
std::pair<Eigen::Vector3d, Eigen::Vector3d> segment(const AttachedShape& s) {
  const auto& c = dynamic_cast<const Capsule&>(*s.shape);
  const Eigen::Vector3d half = s.pose.linear() * Eigen::Vector3d(0, 0, 0.5 * c.length());
  return {s.pose.translation() - half, s.pose.translation() + half};
}

TEST(UrdfTest, PandaCapsulesMatchTheReferenceSegments) {
  KinematicTree tree = load_urdf_file(panda_path());
  struct Expected {
    const char* link;
    int index;
    Eigen::Vector3d p0, p1;
    double r;
  };
  const Expected table[] = {
      {"link0", 0, {-0.09, 0, 0.06}, {-0.06, 0, 0.06}, 0.06},
      {"link1", 0, {0, 0, -0.333}, {0, 0, -0.05}, 0.06},
      {"link2", 0, {0, 0, -0.06}, {0, 0, 0.06}, 0.06},
      {"link3", 0, {0, 0, -0.22}, {0, 0, -0.07}, 0.06},
      {"link4", 0, {0, 0, -0.06}, {0, 0, 0.06}, 0.06},
      {"link5", 0, {0, 0, -0.31}, {0, 0, -0.21}, 0.06},
      {"link5", 1, {0, 0.08, -0.20}, {0, 0.08, -0.06}, 0.025},
      {"link6", 0, {0, 0, -0.07}, {0, 0, 0.01}, 0.05},
      {"link7", 0, {0, 0, -0.06}, {0, 0, 0.08}, 0.04},
      {"link7", 1, {0.038891, 0.038891, 0.082}, {0.045962, 0.045962, 0.082}, 0.03},
      {"hand", 0, {0, -0.05, 0.04}, {0, 0.05, 0.04}, 0.04},
  };
  // The published second hand capsule ((0, -0.05, 0.10)-(0, 0.05, 0.10), r 0.02) envelopes both
  // open fingers and reaches 1.7 cm past the fingertips; dvr's URDF leaves it out on purpose and
  // models the fingers as boxes (domains/assets/panda.urdf), so the hand has one capsule.
  EXPECT_EQ(tree.frame(tree.frame_index("hand")).shapes.size(), 1u);
  for (const Expected& e : table) {
    const Frame& f = tree.frame(tree.frame_index(e.link));
    ASSERT_GT(static_cast<int>(f.shapes.size()), e.index) << e.link;
    const AttachedShape& s = f.shapes[e.index];
    ASSERT_EQ(s.shape->type(), "capsule") << s.name;
    EXPECT_NEAR(dynamic_cast<const Capsule&>(*s.shape).radius(), e.r, 1e-15) << s.name;
    auto [a, b] = segment(s);
    // Either orientation of the segment is the same capsule; the table has 6 decimals.
    const double forward = std::max((a - e.p0).norm(), (b - e.p1).norm());
    const double backward = std::max((a - e.p1).norm(), (b - e.p0).norm());
    EXPECT_LT(std::min(forward, backward), 2e-6) << s.name;
  }
  EXPECT_EQ(tree.frame(tree.frame_index("finger_left")).shapes.at(0).shape->type(), "box");
}

TEST(UrdfTest, TwoRobotsWithPrefixesAndBasePoses) {
  KinematicTree tree;
  UrdfOptions left;
  left.prefix = "left_";
  left.base.translation() << -0.4, -0.3, 0.6;
  UrdfOptions right = left;
  right.prefix = "right_";
  right.base.translation() << 0.4, -0.3, 0.6;
  const UrdfRobot l = add_urdf_file(tree, panda_path(), left);
  const UrdfRobot r = add_urdf_file(tree, panda_path(), right);
  EXPECT_EQ(tree.num_coordinates(), 16);
  EXPECT_EQ(l.coordinates.front(), 0);
  EXPECT_EQ(r.coordinates.front(), 8);
  EXPECT_EQ(tree.coordinate(8).name, "right_joint1");
  EXPECT_EQ(tree.frame(tree.frame_index("right_finger_right")).mimic_source, 15);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(16);
  tree.forward(q);
  EXPECT_LT((tree.pose(tree.frame_index("right_link0")).translation() - Eigen::Vector3d(0.4, -0.3, 0.6)).norm(), 1e-15);
  EXPECT_EQ(tree.frame(tree.frame_index("left_link1")).shapes.at(0).name, "left_link1/c0");
}

TEST(UrdfTest, CapsuleExtensionAndDefaultShapeNames) {
  KinematicTree tree;
  add_urdf_string(tree, robot("  <link name=\"a\">\n"
                              "    <collision><geometry><capsule radius=\"0.1\" length=\"0.4\"/></geometry></collision>\n"
                              "    <collision><geometry><sphere radius=\"0.2\"/></geometry></collision>\n"
                              "    <collision><geometry><cylinder radius=\"0.1\" length=\"0.3\"/></geometry></collision>\n"
                              "  </link>\n"),
                  "caps.urdf");
  const Frame& f = tree.frame(tree.frame_index("a"));
  ASSERT_EQ(f.shapes.size(), 3u);
  EXPECT_EQ(f.shapes[0].shape->type(), "capsule");
  EXPECT_NEAR(dynamic_cast<const Capsule&>(*f.shapes[0].shape).length(), 0.4, 1e-15);
  EXPECT_EQ(f.shapes[1].shape->type(), "sphere");
  EXPECT_EQ(f.shapes[2].shape->type(), "cylinder");
  EXPECT_EQ(f.shapes[0].name, "a/collision0");
}

TEST(UrdfTest, MissingParentLinkNamesJointAndLine) {
  const std::string e = error_of(robot(std::string(kTwoLinks) +
                                       "  <joint name=\"j\" type=\"fixed\">\n"
                                       "    <parent link=\"nope\"/><child link=\"b\"/>\n"
                                       "  </joint>\n"));
  EXPECT_NE(e.find("test.urdf:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("joint[j].parent@link"), std::string::npos) << e;
  EXPECT_NE(e.find("parent link 'nope' of joint 'j' is not defined"), std::string::npos) << e;
}

TEST(UrdfTest, UnknownJointTypeIsNamed) {
  const std::string e = error_of(robot(std::string(kTwoLinks) +
                                       "  <joint name=\"j\" type=\"spherical\">\n"
                                       "    <parent link=\"a\"/><child link=\"b\"/>\n"
                                       "  </joint>\n"));
  EXPECT_NE(e.find("test.urdf:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown joint type 'spherical'"), std::string::npos) << e;
}

// Fuzz finding: a UTF-8 lead byte at the very end of the text made TinyXML read past the
// terminator (heap-buffer-overflow). Malformed UTF-8 is now an input error with its line and
// column, before TinyXML sees the text; well-formed multi-byte text still loads.
TEST(UrdfTest, MalformedUtf8IsAnErrorWithLineAndColumn) {
  const std::string ok = robot("  <link name=\"a\"/>\n  <!-- caf\xC3\xA9, \xE2\x82\xAC, \xF0\x9F\x98\x80 -->\n");
  EXPECT_EQ(error_of(ok), "");
  const std::string truncated = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\"/>\n  <joint rpy=\"1.57\xD4";
  EXPECT_EQ(error_of(truncated), "test.urdf:4:19: malformed UTF-8: byte 0xD4 does not start a valid sequence");
  for (const std::string& bad : {std::string("\x80"), std::string("\xC0\xAF"), std::string("\xE0\x80\xAF"),
                                 std::string("\xED\xA0\x80"), std::string("\xF4\x90\x80\x80"),
                                 std::string("\xF5\x80\x80\x80"), std::string("\xE2\x82")}) {
    const std::string e = error_of(robot("  <link name=\"a" + bad + "\"/>\n"));
    EXPECT_EQ(e.rfind("test.urdf:3:16: malformed UTF-8: byte 0x", 0), 0u) << e;
  }
}

TEST(UrdfTest, MalformedNumbersAreNamed) {
  const std::string e = error_of(robot(std::string(kTwoLinks) +
                                       "  <joint name=\"j\" type=\"revolute\">\n"
                                       "    <parent link=\"a\"/><child link=\"b\"/>\n"
                                       "    <origin xyz=\"0 0 0.3x\"/>\n"
                                       "    <limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>\n"
                                       "  </joint>\n"));
  EXPECT_NE(e.find("test.urdf:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("joint[j].origin@xyz"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed number '0.3x'"), std::string::npos) << e;

  const std::string count = error_of(robot(std::string(kTwoLinks) +
                                           "  <joint name=\"j\" type=\"fixed\">\n"
                                           "    <parent link=\"a\"/><child link=\"b\"/>\n"
                                           "    <origin xyz=\"0 0\"/>\n"
                                           "  </joint>\n"));
  EXPECT_NE(count.find("expected 3 numbers"), std::string::npos) << count;

  const std::string limit = error_of(robot(std::string(kTwoLinks) +
                                           "  <joint name=\"j\" type=\"prismatic\">\n"
                                           "    <parent link=\"a\"/><child link=\"b\"/>\n"
                                           "    <limit lower=\"-1\" upper=\"one\" velocity=\"1\" effort=\"1\"/>\n"
                                           "  </joint>\n"));
  EXPECT_NE(limit.find("joint[j].limit@upper"), std::string::npos) << limit;
}

TEST(UrdfTest, StructuralErrors) {
  EXPECT_NE(error_of("<robot name=\"r\"><link name=\"a\"></robot>").find("XML syntax error"), std::string::npos);
  EXPECT_NE(error_of("<model/>").find("root element <robot>"), std::string::npos);
  EXPECT_NE(error_of(robot("  <link name=\"a\"/>\n  <link name=\"a\"/>\n")).find("duplicate link 'a'"),
            std::string::npos);
  EXPECT_NE(error_of(robot(std::string(kTwoLinks) +
                           "  <joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"))
                .find("needs <limit"),
            std::string::npos);
  EXPECT_NE(error_of(robot("  <link name=\"a\"><collision><geometry><mesh filename=\"x.stl\"/></geometry></collision></link>\n"))
                .find("mesh collision geometry is not supported"),
            std::string::npos);
  EXPECT_NE(error_of(robot("  <link name=\"a\"><collision><geometry><capsule radius=\"-1\" length=\"1\"/></geometry></collision></link>\n"))
                .find("radius must be positive"),
            std::string::npos);
  // Not connected: urdfdom's own complaint (two root links) is captured into the error.
  const std::string roots = error_of(robot(kTwoLinks));
  EXPECT_NE(roots.find("urdfdom rejected the file"), std::string::npos) << roots;
}

// Found by fuzzing (fuzz/fuzz_urdf, LeakSanitizer): a joint whose child is its own parent (or
// any joint cycle) reached urdfdom, whose link graph then leaked a shared-pointer cycle. dvr's
// validation pass rejects it first, with the joint's line.
TEST(UrdfTest, JointCyclesAndSecondParentsAreRejectedBeforeUrdfdom) {
  const std::string self = error_of(robot(std::string(kTwoLinks) +
                                          "  <joint name=\"j\" type=\"fixed\">\n"
                                          "    <parent link=\"a\"/><child link=\"a\"/>\n"
                                          "  </joint>\n"));
  EXPECT_EQ(self, "test.urdf:5:3: joint[j]: joints form a cycle through link 'a' (expected a tree of links)");
  const std::string cycle = error_of(robot(std::string(kTwoLinks) +
                                           "  <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
                                           "  <joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n"));
  EXPECT_EQ(cycle, "test.urdf:6:3: joint[k]: joints form a cycle through link 'a' (expected a tree of links)");
  const std::string two = error_of(robot(std::string(kTwoLinks) + "  <link name=\"c\"/>\n" +
                                         "  <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"
                                         "  <joint name=\"k\" type=\"fixed\"><parent link=\"c\"/><child link=\"b\"/></joint>\n"));
  EXPECT_EQ(two, "test.urdf:7:3: joint[k].child@link: link 'b' is already the child of joint 'j' (a link has at most one "
                 "parent joint)");
}

TEST(UrdfTest, ErrorsInFilesNameTheFile) {
  const std::string path = testing::scratch_dir() + "/broken.urdf";
  core::write_file_atomically(path, robot(std::string(kTwoLinks) +
                                          "  <joint name=\"j\" type=\"hinge\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"));
  KinematicTree tree;
  try {
    add_urdf_file(tree, path);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":5:", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace dvr::geometry
