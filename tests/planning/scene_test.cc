// Planning scene files: the shipped scenes load with their domain, and bad files give one
// InputError naming the file, the line and the key.
#include "planning/scene.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "core/error.h"
#include "domains/pick_place/domain.h"
#include "tests/testing/test_paths.h"

namespace dvr::planning {
namespace {

std::string scene_path(const std::string& name) {
  return dvr::testing::source_dir() + "/domains/pick_place/scenes/" + name + ".yaml";
}

// A valid scene text with `extra` appended and `object`/`region` as the goal.
std::string scene_text(const std::string& goal = "{object: b1, region: goal}", const std::string& extra = "",
                       const std::string& domain = "pick_place") {
  return "name: t\n"
         "domain: " + domain + "\n"
         "world:\n"
         "  frames:\n"
         "    - {name: table, pose: {xyz: [0, 0, 0.6]}, shapes: [{pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]}\n"
         "  robots:\n"
         "    - {urdf: \"dvr:panda.urdf\", prefix: left_, parent: table, pose: {xyz: [-0.4, -0.3, 0]}}\n"
         "    - {urdf: \"dvr:panda.urdf\", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0]}}\n"
         "  objects:\n"
         "    - {name: b1, parent: table, pose: {xyz: [0.6, 0, 0.03]}, shapes: [{shape: {type: box, size: [0.05, 0.05, 0.06]}}]}\n"
         "regions:\n"
         "  goal: {surface: table, center: [0.4, 0.3], half: [0.05, 0.05]}\n"
         "goal: " + goal + "\n" + extra;
}

// The message of the InputError that loading `text` throws ("" when none is thrown).
std::string load_error(const std::string& text) {
  try {
    planning_scene_from_string(text, "bad.yaml", ".");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PlanningScene, ShippedScenesLoadWithTheirGoal) {
  for (const char* name : {"direct", "occupied", "handover", "handover_occupied", "too_wide", "out_of_reach",
                           "cylinder", "five_boxes"}) {
    SCOPED_TRACE(name);
    const PlanningScene s = load_planning_scene(scene_path(name));
    EXPECT_EQ(s.domain->name(), "pick_place");
    EXPECT_EQ(s.name, name);
    ASSERT_EQ(s.world.robots.size(), 2u);
    EXPECT_EQ(s.domain_data<domains::pick_place::Goal>().object, "b1");
    EXPECT_EQ(s.regions.count("goal"), 1u);
  }
  EXPECT_EQ(load_planning_scene(scene_path("five_boxes")).world.objects.size(), 5u);
}

TEST(PlanningScene, ValidTextLoads) {
  const PlanningScene s = planning_scene_from_string(scene_text(), "ok.yaml", ".");
  EXPECT_EQ(s.world.objects, std::vector<std::string>{"b1"});
  EXPECT_NEAR(s.regions.at("goal").half.x(), 0.05, 1e-12);
}

// Found by fuzzing (fuzz/fuzz_motion_scene, through the same check in geometry/world.cc): a path
// the system cannot look up (a name longer than NAME_MAX) made std::filesystem::exists throw its
// filesystem_error instead of the one-line error.
TEST(PlanningScene, WorldPathThatCannotBeLookedUpIsAnInputError) {
  const std::string name(300, 'w');
  EXPECT_EQ(load_error("name: s\ndomain: pick_place\nworld: " + name + "\n"),
            "bad.yaml:3: world: world file './" + name + "' cannot be looked up (File name too long)");
}

TEST(PlanningScene, WorldPathThatIsADirectoryNamesTheSceneFileAndKey) {
  EXPECT_EQ(load_error("name: s\ndomain: pick_place\nworld: .\n"),
            "bad.yaml:3: world: world file './.' is a directory, expected a world YAML file");
}

TEST(PlanningScene, BadFilesNameFileLineAndKey) {
  // Unknown goal object: line 13 is the goal line.
  std::string e = load_error(scene_text("{object: b9, region: goal}"));
  EXPECT_NE(e.find("bad.yaml:13"), std::string::npos) << e;
  EXPECT_NE(e.find("goal.object"), std::string::npos) << e;
  EXPECT_NE(e.find("b9"), std::string::npos) << e;
  e = load_error(scene_text("{object: b1, region: shelf}"));
  EXPECT_NE(e.find("goal.region"), std::string::npos) << e;
  e = load_error(scene_text("{object: b1}"));
  EXPECT_NE(e.find("region"), std::string::npos) << e;
  e = load_error(scene_text("{object: b1, region: goal, colour: red}"));
  EXPECT_NE(e.find("colour"), std::string::npos) << e;
  e = load_error(scene_text("{object: b1, region: goal}", "", "juggling"));
  EXPECT_NE(e.find("bad.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("juggling"), std::string::npos) << e;
  EXPECT_NE(e.find("pick_place"), std::string::npos) << e;  // lists the known domains
  e = load_error(scene_text("{object: b1, region: goal}", "actions: []\n"));
  EXPECT_NE(e.find("actions"), std::string::npos) << e;
  e = load_error(scene_text("{object: b1, region: goal}", "regions2: 1\n"));
  EXPECT_NE(e.find("regions2"), std::string::npos) << e;
  e = load_error(scene_text() + "  : [\n");  // YAML syntax
  EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  // A region that pick_place cannot use, and a non-positive region size.
  std::string text = scene_text();
  text.replace(text.find("regions:\n"), 9, "regions:\n  shelf: {surface: table, center: [0, 0.3], half: [0.1, 0.1]}\n");
  e = load_error(text);
  EXPECT_NE(e.find("regions.shelf"), std::string::npos) << e;
  text = scene_text();
  text.replace(text.find("half: [0.05, 0.05]"), 18, "half: [0.05, -0.05]");
  e = load_error(text);
  EXPECT_NE(e.find("regions.goal.half"), std::string::npos) << e;
  // An object name that is not a PDDL identifier.
  text = scene_text("{object: B1, region: goal}");
  text.replace(text.find("name: b1"), 8, "name: B1");
  e = load_error(text);
  EXPECT_NE(e.find("'B1'"), std::string::npos) << e;
  EXPECT_NE(e.find("PDDL name"), std::string::npos) << e;
}

TEST(PlanningScene, TableRegionIsTheTopLessTheMargin) {
  const PlanningScene s = planning_scene_from_string(scene_text(), "ok.yaml", ".");
  const motion::Region r = motion::table_region(s.world, 0.05);
  EXPECT_NEAR(r.center.norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.half.x(), 1.15 - 0.05, 1e-12);
  EXPECT_NEAR(r.half.y(), 0.62 - 0.05, 1e-12);
}

TEST(SampledSceneTags, SplitAtTheFirstEqualsSign) {
  EXPECT_EQ(split_tag("goal=occupied"), (std::pair<std::string, std::string>{"goal", "occupied"}));
  EXPECT_EQ(split_tag("shapes=box,cylinder"),
            (std::pair<std::string, std::string>{"shapes", "box,cylinder"}));
  EXPECT_EQ(split_tag("a=b=c"), (std::pair<std::string, std::string>{"a", "b=c"}));
  EXPECT_EQ(split_tag("flag"), (std::pair<std::string, std::string>{"flag", ""}));
  EXPECT_EQ(split_tag("key="), (std::pair<std::string, std::string>{"key", ""}));
}

}  // namespace
}  // namespace dvr::planning
