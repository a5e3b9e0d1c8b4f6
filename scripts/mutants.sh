#!/usr/bin/env bash
# Deliberate source changes ("mutants") that the test suite must catch (issue 14, part 2).
# Each mutant is a file, an exact text found once in it, its replacement, and the test target(s)
# and gtest filter(s) expected to fail. The committed tree (git archive HEAD) is copied to a
# scratch directory and built once; then each mutant is applied alone, only its test targets are
# rebuilt, its named tests run, and the file is restored. A mutant is "caught" when a named test
# fails, "missed" when they all pass, "build" when the mutated tree does not compile (not a test
# catch) and "stale" when its text is no longer in the file. Prints one line per mutant and the
# total; logs go to <scratch>/logs/<id>.log. Exit status 0 when every mutant is caught.
#   bash scripts/mutants.sh [ID ...]       all mutants, or only the listed ids
# Environment: SCRATCH (default build-mutants/tree, under the repository so that ccache's
# base_dir shares objects with the main build), JOBS (default 2).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
scratch="${SCRATCH:-$repo/build-mutants/tree}"
jobs="${JOBS:-2}"

rm -rf "$scratch"
mkdir -p "$scratch/logs"
git -C "$repo" archive HEAD | tar -x -C "$scratch"
# ccache when it is installed (it is not among the packages setup.sh installs): without it each
# run builds its targets from scratch.
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$scratch" -B "$scratch/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  >"$scratch/logs/configure.log"

exec python3 - "$scratch" "$jobs" "$@" <<'PY'
import os, re, subprocess, sys

scratch, jobs, only = sys.argv[1], sys.argv[2], set(sys.argv[3:])

# (id, file, find, replace, [(test target, gtest filter), ...])
MUTANTS = [
    # --- issue 14 (b): changes that survived the whole suite before
    ("prism_support_x0.9", "geometry/shape.cc",
     "return Eigen::Vector3d(polygon_[best].x(), polygon_[best].y(), sign_or_one(d.z()) * 0.5 * height_);",
     "return 0.9 * Eigen::Vector3d(polygon_[best].x(), polygon_[best].y(), sign_or_one(d.z()) * 0.5 * height_);",
     [("dvr_geometry_tests", "Shape.PrismSupportIsTheBestCornerByBruteForce")]),
    ("prism_support_x1.1", "geometry/shape.cc",
     "return Eigen::Vector3d(polygon_[best].x(), polygon_[best].y(), sign_or_one(d.z()) * 0.5 * height_);",
     "return 1.1 * Eigen::Vector3d(polygon_[best].x(), polygon_[best].y(), sign_or_one(d.z()) * 0.5 * height_);",
     [("dvr_geometry_tests", "Shape.PrismSupportIsTheBestCornerByBruteForce")]),
    ("prism_local_aabb_shrunk", "geometry/shape.cc",
     "box.hi.head<2>() = box.hi.head<2>().cwiseMax(p);",
     "box.hi.head<2>() = box.hi.head<2>().cwiseMax(p - Eigen::Vector2d::Constant(0.002));",
     [("dvr_geometry_tests", "Shape.PolytopeAabbIsTheBoxOfItsCorners")]),
    ("prism_world_aabb_shrunk", "geometry/shape.cc",
     "  return aabb_from_support(*this, pose);\n}",
     "  Aabb b = aabb_from_support(*this, pose);\n"
     "  if (type() == \"prism\") b.lo.array() += 0.002, b.hi.array() -= 0.002;\n  return b;\n}",
     [("dvr_geometry_tests", "CollisionWorld.PrismsJustInsideTheCutoffAreReported:"
                             "CollisionWorld.BroadphaseCandidatesAreThePairsWithNearBounds")]),
    ("inside_box_margin_sign", "motion/features.cc",
     "y[2 * i] = c - half_[a] + margin_;\n      y[2 * i + 1] = -c - half_[a] + margin_;",
     "y[2 * i] = c - half_[a] - margin_;\n      y[2 * i + 1] = -c - half_[a] - margin_;",
     [("motion_test", "FeaturesTest.InsideBoxRowsAtAHandPlacedPoint")]),
    ("top_grasp_centring_axes_swapped", "domains/pick_place/skills.cc",
     "half[ax.a] = 0.005;\n  half[ax.b] = std::max(0.0, 0.5 * size[ax.b] - kGraspFaceMargin);",
     "half[ax.b] = 0.005;\n  half[ax.a] = std::max(0.0, 0.5 * size[ax.b] - kGraspFaceMargin);",
     [("pick_place_skills_test", "PickPlaceSkillsTest.EveryTopGraspModeClosesAlongItsSignedAxisAndCentresAcrossIt")]),
    ("top_grasp_sign_ignored", "domains/pick_place/skills.cc",
     "t.sign = (mode % 2 == 1) ? 1.0 : -1.0;",
     "t.sign = 1.0;",
     [("pick_place_skills_test", "PickPlaceSkillsTest.EveryTopGraspModeClosesAlongItsSignedAxisAndCentresAcrossIt")]),
    ("width_row_value_free_axis", "domains/pick_place/skills.cc",
     "constant(tag + \".width\", size[ax.a] - kMaxGraspWidth)",
     "constant(tag + \".width\", size[ax.b] - kMaxGraspWidth)",
     [("pick_place_skills_test", "PickPlaceSkillsTest.WidthRowOfATooWideObjectIsItsExcessWidth")]),
    ("width_row_condition_free_axis", "domains/pick_place/skills.cc",
     "if (size[ax.a] > kMaxGraspWidth) {",
     "if (size[ax.b] > kMaxGraspWidth) {",
     [("pick_place_skills_test", "PickPlaceSkillsTest.WidthRowOfATooWideObjectIsItsExcessWidth")]),
    # --- issue 14 (c): interruption and time budgets
    ("search_interrupt_reported_as_budget", "logic/search_run.cc",
     "stopped_ = SearchStatus::kInterrupted;",
     "stopped_ = SearchStatus::kBudgetExhausted;",
     [("dvr_logic_tests", "AllStrategies.StopWithInterruptedAfterTheNlpInHand")]),
    ("search_zero_budget_expires_at_once", "logic/search_run.cc",
     "deadline_(options.time_budget)",
     "deadline_(options.time_budget > 0 ? options.time_budget : 1e-12)",
     [("dvr_logic_tests", "AllStrategies.ZeroNegativeOrInfiniteTimeBudgetIsNoBudget")]),
    ("ipopt_interrupt_as_solver_error", "solvers/ipopt_solver.cc",
     "result.status = Status::kTimeLimit;\n          result.message += \" (interrupted)\";",
     "result.status = Status::kSolverError;\n          result.message += \" (interrupted)\";",
     [("dvr_solvers_ipopt_tests", "IpoptSolver.InterruptStopsTheSolveAsATimeLimit")]),
    # --- issue 14 (d): wrong refusals and wrong statuses for feasible problems
    ("mma_refuses_inequalities", "solvers/nlopt_solver.cc",
     "if (m_eq > 0 && !spec_.equalities) {",
     "if (m_eq + m_ineq > 0 && !spec_.equalities) {",
     [("dvr_solvers_problem_file_conformance_tests", "*nlopt_mma*")]),
    ("ceres_undeclared_cost_row_refusal", "solvers/ceres_solver.cc",
     "    c.cost_rows = false;\n",
     "",
     [("dvr_solvers_problem_file_conformance_tests", "*ceres_auglag*")]),
    ("cli_caps_max_iterations", "apps/cmd_solvers.cc",
     "if (args.max_iterations >= 0) base.max_iterations = args.max_iterations;",
     "if (args.max_iterations >= 0) base.max_iterations = std::min(args.max_iterations, 10);",
     [("dvr_apps_solvers_cli_tests", "SolversCli.CompareSolvesFeasibleProblemsToTheirOptimum")]),
    # --- more core geometry / solver / motion changes
    ("box_support_x0.9", "geometry/shape.cc",
     "return 0.5 * Eigen::Vector3d(sign_or_one(d.x()) * size_.x()",
     "return 0.45 * Eigen::Vector3d(sign_or_one(d.x()) * size_.x()",
     [("dvr_geometry_tests", "Shape.*")]),
    ("capsule_support_short", "geometry/shape.cc",
     "p.z() += sign_or_one(d.z()) * 0.5 * length_;",
     "p.z() += sign_or_one(d.z()) * 0.45 * length_;",
     [("dvr_geometry_tests", "Shape.*:CollisionWorld.*")]),
    ("axis_alignment_jacobian_sign", "motion/features.cc",
     "J[0]->row(0).noalias() = v.transpose() * ja + u.transpose() * jb;",
     "J[0]->row(0).noalias() = v.transpose() * ja - u.transpose() * jb;",
     [("motion_test", "FeaturesTest.AxisAlignment")]),
    ("inside_box_jacobian_sign", "motion/features.cc",
     "J[0]->row(2 * i + 1) = -cols(jp_, s).row(a);",
     "J[0]->row(2 * i + 1) = cols(jp_, s).row(a);",
     [("motion_test", "FeaturesTest.InsideBox")]),
    ("max_violation_signed_equalities", "solvers/assembly.cc",
     "for (double r : b.rows) worst = std::max(worst, std::isnan(r) ? kInf : std::abs(r));",
     "for (double r : b.rows) worst = std::max(worst, std::isnan(r) ? kInf : r);",
     [("dvr_solvers_assembly_tests", "ProgramAssembly.NegativeEqualityResidualIsAViolationOfItsMagnitude")]),
    ("side_handover_width_axis", "domains/pick_place/skills.cc",
     "  if (size[b] > kMaxGraspWidth) {\n    spec.add(tag + \".width\", constant(tag + \".width\", size[b] - kMaxGraspWidth)",
     "  if (size[a] > kMaxGraspWidth) {\n    spec.add(tag + \".width\", constant(tag + \".width\", size[a] - kMaxGraspWidth)",
     [("pick_place_skills_test", "PickPlaceSkillsTest.SideHandoverWidthRowIsTheExcessAcrossTheClosingAxis")]),
    # --- the evaluation and datagen additions of issue 13
    ("chunk_ids_cache_stale", "learning/dataset.cc",
     "if (!ec && known != read_ids_.end() && known->second.size == size && known->second.mtime == mtime) {",
     "if (known != read_ids_.end()) {",
     [("dvr_learning_tests", "LearningDatasetChunks.FinishedIdsFollowChunksThatAreReplacedOrRemoved")]),
    ("eval_objects_cycle_shifted", "planning/eval.cc",
     "return low + static_cast<int>(index % static_cast<std::uint64_t>(high - low + 1));",
     "return low + static_cast<int>((index + 1) % static_cast<std::uint64_t>(high - low + 1));",
     [("dvr_apps_eval_cli_tests", "EvalCli.ObjectRangeCyclesTheSceneSizes")]),
    ("eval_plot_path_nlps_wrong_level", "apps/plot_eval.py",
     'path = per_length(runs, strategies, lambda r: r["nlps"]["path"])',
     'path = per_length(runs, strategies, lambda r: r["nlps"]["sequence"])',
     [("dvr_apps_eval_cli_tests", "EvalCli.ReportMatchesSeparatePlansAndResumes")]),
    ("shipped_model_never_found", "apps/model_predictor.cc",
     'return std::filesystem::exists(path) ? path : "";',
     'return std::filesystem::exists(path + ".x") ? path : "";',
     [("dvr_learning_cli_tests", "LearningShippedModelCli.LearnedStrategiesDefaultToModelsDomainDvrm")]),
    # The motion into and out of a contact between slices (ContactSpec::penetration).
    ("contact_inside_checked", "motion/collision_policy.cc",
     "  if (inside || !allowed_by_kind(t, mode, cand, pair)) return rule;",
     "  if (!allowed_by_kind(t, mode, cand, pair)) return rule;",
     [("motion_test", "PathProblemTest.BetweenSliceCheckLetsAPartComingToAContactReachItsPenetrationOnly")]),
    ("contact_end_plain_limit", "motion/path_problem.cc",
     "if (rule->contact_end && d >= std::min(limit, 0.0) - rule->penetration) continue;",
     "if (rule->contact_end && d >= limit) continue;",
     [("motion_test", "PathProblemTest.BetweenSliceCheckLetsAPartComingToAContactReachItsPenetrationOnly")]),
    ("contact_end_rows_use_margin", "motion/path_problem.cc",
     "rule.contact_end ? -rule.penetration : spec_.collisions.margin",
     "spec_.collisions.margin",
     [("motion_test", "PathProblemTest.BetweenSliceRowsEnteringAContactAllowItsPenetration")]),
    ("contact_end_closest_point_only", "motion/path_problem.cc",
     "if (every_point && rule->contact_end) {",
     "if (every_point && !rule->contact_end) {",
     [("motion_test", "PathProblemTest.BetweenSliceCheckOfAContactsEndsUsesItsOwnGrid")]),
    # --- collision rounds from the last multipliers
    ("round_duals_not_passed", "motion/bounds.cc",
     "if (spec.collisions.round_duals && !r.solver.duals.empty() &&",
     "if (false && spec.collisions.round_duals && !r.solver.duals.empty() &&",
     [("motion_test", "TrajectoryTest.CollisionRoundsFromTheLastMultipliersKeepTheObstacleClear")]),
    ("ipopt_warm_start_off", "solvers/ipopt_solver.cc",
     'if (warm != nullptr) ipopt_options->SetStringValue("warm_start_init_point", "yes");',
     "(void)warm;",
     [("dvr_solvers_ipopt_tests", "IpoptSolver.StartsFromGivenMultipliers")]),
    ("ipopt_duals_unreported", "solvers/ipopt_solver.cc",
     "result.duals = tnlp->duals();",
     "result.duals = Duals{};",
     [("dvr_solvers_ipopt_tests", "IpoptSolver.ReportsTheMultipliersAtTheOptimum")]),
]

def log_path(name):
    return os.path.join(scratch, "logs", name + ".log")

def build(targets, log):
    with open(log, "a") as out:
        cmd = ["cmake", "--build", os.path.join(scratch, "build"), "-j", jobs, "--target"] + sorted(set(targets))
        return subprocess.run(cmd, stdout=out, stderr=subprocess.STDOUT).returncode == 0

def binary(target):
    for root, _, files in os.walk(os.path.join(scratch, "build")):
        if target in files and os.access(os.path.join(root, target), os.X_OK):
            return os.path.join(root, target)
    raise SystemExit("mutants: no binary for target " + target)

def run_tests(tests, log):
    """Returns (all passed, number of tests run)."""
    ok, ran = True, 0
    with open(log, "a") as out:
        for target, filt in tests:
            out.write("\n=== %s --gtest_filter=%s\n" % (target, filt))
            out.flush()
            p = subprocess.run([binary(target), "--gtest_filter=" + filt], stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True, cwd=os.path.join(scratch, "build"))
            out.write(p.stdout)
            m = re.search(r"\[==========\] (\d+) tests? from", p.stdout)
            ran += int(m.group(1)) if m else 0
            ok = ok and p.returncode == 0
    return ok, ran

selected = [m for m in MUTANTS if not only or m[0] in only]
unknown = only - {m[0] for m in MUTANTS}
if unknown:
    raise SystemExit("mutants: unknown ids " + ", ".join(sorted(unknown)))

# Baseline: the unmutated tree builds and every named test passes (and exists).
targets = [t for m in selected for t, _ in m[4]]
print("mutants: building %d test targets in %s" % (len(set(targets)), scratch), flush=True)
if not build(targets, log_path("baseline")):
    raise SystemExit("mutants: the unmutated tree does not build (see %s)" % log_path("baseline"))
for m in selected:
    ok, ran = run_tests(m[4], log_path("baseline"))
    if not ok or ran == 0:
        raise SystemExit("mutants: %s: the named tests %s on the unmutated tree (see %s)"
                         % (m[0], "fail" if not ok else "match nothing", log_path("baseline")))

results = []
for ident, rel, find, replace, tests in selected:
    path = os.path.join(scratch, rel)
    original = open(path).read()
    log = log_path(ident)
    open(log, "w").close()
    if original.count(find) != 1:
        verdict = "stale"
    else:
        with open(path, "w") as f:
            f.write(original.replace(find, replace, 1))
        try:
            if not build([t for t, _ in tests], log):
                verdict = "build"
            else:
                ok, _ = run_tests(tests, log)
                verdict = "missed" if ok else "caught"
        finally:
            with open(path, "w") as f:
                f.write(original)
    names = ", ".join(f for _, f in tests)
    print("%-8s %-38s %s" % (verdict, ident, names), flush=True)
    results.append(verdict)

caught = results.count("caught")
print("mutants: caught %d of %d (missed %d, build errors %d, stale %d)"
      % (caught, len(results), results.count("missed"), results.count("build"), results.count("stale")))
sys.exit(0 if caught == len(results) else 1)
PY
