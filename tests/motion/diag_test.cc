#include <gtest/gtest.h>
#include <iostream>
#include "motion/bounds.h"
#include "motion/scene.h"
#include "solvers/assembly.h"
#include "tests/testing/test_paths.h"
namespace dvr::motion {
TEST(Diag, X0) {
  const Scene s = load_scene(dvr::testing::source_dir() + "/motion/scenes/pick_place.yaml");
  BoundOptions o; o.steps_per_phase = 5;
  const BoundResult seq = solve_sequence_bound(s.builder(), 2, o);
  std::cerr << seq.summary() << "\n";
  PathSpec spec = s.spec(2);
  PathProblem p(spec, Timing{2, 5, 1.0, 2});
  auto x0 = p.interpolated_guess(seq.keys, seq.switch_values);
  solvers::ProgramAssembly a(p.program());
  for (auto& v : a.violations(x0.data(), 1e-3)) std::cerr << v.label << " " << v.value << "\n";
}
}
