#include "core/config.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"

namespace dvr::core {
namespace {

ConfigNode parse(const std::string& text) { return ConfigNode::load_string(text, "solver.yaml"); }

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(ConfigNode, ReadsTypedScalarsAndNestedKeys) {
  auto root = parse("solver:\n  id: ipopt\n  options:\n    max_iter: 50\n    tol: 1e-6\n    verbose: true\n");
  EXPECT_EQ(root["solver"].get<std::string>("id"), "ipopt");
  EXPECT_EQ(root["solver"]["options"].get<int>("max_iter"), 50);
  EXPECT_DOUBLE_EQ(root["solver"]["options"].get<double>("tol"), 1e-6);
  EXPECT_TRUE(root["solver"]["options"].get<bool>("verbose"));
  EXPECT_EQ(root["solver"].get<int>("missing", 7), 7);
}

TEST(ConfigNode, WrongTypeNamesFileLineKeyExpectedAndFound) {
  auto root = parse("solver:\n  options:\n    max_iter: abc\n");
  EXPECT_EQ(error_of([&] { root["solver"]["options"].get<int>("max_iter"); }),
            "solver.yaml:3: solver.options.max_iter: expected an integer, got \"abc\"");
}

TEST(ConfigNode, MissingKeyIsNamedWithItsPath) {
  auto root = parse("solver:\n  id: ipopt\n");
  EXPECT_EQ(error_of([&] { root["solver"]["options"]; }),
            "solver.yaml:2: solver.options: missing required key");
}

TEST(ConfigNode, SyntaxErrorReportsLine) {
  std::string message = error_of([] { parse("a: [1, 2\nb: 3\n"); });
  EXPECT_EQ(message.rfind("solver.yaml:", 0), 0u) << message;
  EXPECT_NE(message.find("YAML syntax error"), std::string::npos) << message;
}

TEST(ConfigNode, VectorsCheckLengthAndElementType) {
  auto root = parse("size: [0.1, 0.2, 0.3]\nbad: [0.1, x]\n");
  EXPECT_EQ(root["size"].as_vector<double>(3), (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(error_of([&] { root["size"].as_vector<double>(2); }),
            "solver.yaml:1: size: expected a sequence of 2 values, got 3 values");
  EXPECT_EQ(error_of([&] { root["bad"].as_vector<double>(); }),
            "solver.yaml:2: bad[1]: expected a number, got \"x\"");
}

TEST(ConfigNode, UnknownKeysAreRejected) {
  auto root = parse("id: ipopt\nmax_itr: 3\n");
  EXPECT_EQ(error_of([&] { root.require_only_keys({"id", "max_iter"}); }),
            "solver.yaml:2: max_itr: unknown key (expected one of: id, max_iter)");
}

TEST(ConfigNode, IntegerRejectsFractionsAndOverflow) {
  auto root = parse("a: 1.5\nb: 99999999999\n");
  EXPECT_THROW(root.get<int>("a"), InputError);
  EXPECT_THROW(root.get<int>("b"), InputError);
  EXPECT_EQ(root.get<long>("b"), 99999999999L);
}

// Found by fuzzing (fuzz/fuzz_solver_plan, fuzz/fuzz_world): a map whose key is itself a sequence
// or a map made keys() and require_only_keys() leak yaml-cpp's bad-conversion exception.
TEST(ConfigNode, NonScalarKeysAreInputErrors) {
  auto root = parse("id: ipopt\n[ipopt, lsqp]: 1\n");
  EXPECT_EQ(error_of([&] { root.keys(); }), "solver.yaml:2: expected a plain key, got a sequence as a key");
  EXPECT_EQ(error_of([&] { root.require_only_keys({"id"}); }),
            "solver.yaml:2: expected a plain key, got a sequence as a key");
  auto nested = parse("shape:\n  type: box\n  {size: 1}: 2\n");
  EXPECT_EQ(error_of([&] { nested["shape"].require_only_keys({"type", "size"}); }),
            "solver.yaml:3: shape: expected a plain key, got a map as a key");
  // A null key keeps its YAML spelling.
  EXPECT_EQ(parse("~: 1\n").keys(), std::vector<std::string>{"null"});
}

TEST(ConfigNode, MissingFileIsAnInputError) {
  EXPECT_EQ(error_of([] { ConfigNode::load_file("/nonexistent/dir/x.yaml"); }),
            "/nonexistent/dir/x.yaml: cannot open file");
}

// Fuzz finding (planning_scene, `world: .`): a directory opens as a stream and used to fail only
// when read, with a std::ios_base::failure that escaped every loader. Now a one-line InputError.
TEST(ConfigNode, ADirectoryIsAnInputErrorNotAStreamFailure) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  EXPECT_EQ(error_of([&] { ConfigNode::load_file(dir); }), dir + ": is a directory, expected a file");
  EXPECT_THROW(read_file(dir), InputError);
}

}  // namespace
}  // namespace dvr::core
