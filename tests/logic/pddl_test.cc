// The PDDL reader (errors with file:line:column) and grounding semantics.
#include "logic/pddl.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/atomic_file.h"
#include "domains/pick_place/problem.h"
#include "domains/pushing/problem.h"
#include "logic/task.h"
#include "tests/testing/test_paths.h"

namespace dvr::logic {
namespace {

const char* kTiny = R"((define (domain tiny)
  (:requirements :strips :typing :negative-preconditions :equality :conditional-effects)
  (:types light switch - object)
  (:constants main - switch)
  (:predicates (on ?l - light) (wired ?l - light ?s - switch) (broken ?l - light))
  ;; @split flip :operator ?s :object
  (:action flip
    :parameters (?s - switch)
    :precondition (and)
    :effect (forall (?l - light)
              (when (and (wired ?l ?s) (not (broken ?l)))
                (and (when (on ?l) (not (on ?l))) (when (not (on ?l)) (on ?l))))))
  (:action swap
    :parameters (?a - light ?b - light)
    :precondition (and (on ?a) (not (on ?b)) (not (= ?a ?b)))
    :effect (and (not (on ?a)) (on ?b))))
)";

std::string error_of(const std::string& domain_text, const std::string& problem_text = "") {
  try {
    Domain d = parse_domain(domain_text, "d.pddl");
    if (!problem_text.empty()) parse_problem(problem_text, "p.pddl", d);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PddlReader, ReadsTypesConstantsPredicatesAndActions) {
  Domain d = parse_domain(kTiny, "tiny.pddl");
  EXPECT_EQ(d.name, "tiny");
  EXPECT_EQ(d.requirements.size(), 5u);
  EXPECT_EQ(d.type_parent.at("light"), "object");
  ASSERT_EQ(d.constants.size(), 1u);
  EXPECT_EQ(d.constants[0].type, "switch");
  ASSERT_EQ(d.actions.size(), 2u);
  const ActionSchema& flip = d.actions[0];
  ASSERT_EQ(flip.effects.size(), 2u);  // two (when ...) clauses under one forall
  EXPECT_EQ(flip.effects[0].forall_vars.size(), 1u);
  EXPECT_EQ(flip.effects[0].condition.size(), 3u);  // wired, not broken, on
  EXPECT_EQ(flip.operator_params, std::vector<int>{0});
  EXPECT_TRUE(flip.object_params.empty());
  EXPECT_EQ(d.actions[1].object_params, (std::vector<int>{0, 1}));  // no annotation: all objects
  EXPECT_EQ(d.actions[1].precondition.size(), 3u);
}

TEST(PddlReader, ErrorsNameFileLineAndColumn) {
  // Unbalanced: the list opened at line 1 column 1 never closes.
  EXPECT_EQ(error_of("(define (domain x)\n  (:predicates (p))\n"),
            "d.pddl:1:1: unbalanced '(': the list opened here is never closed");
  EXPECT_EQ(error_of("(define (domain x)))"), "d.pddl:1:20: unbalanced ')': no list is open");
  EXPECT_EQ(error_of("(define (domain x)\n (:requirements :strips :fluents))"),
            "d.pddl:2:25: unsupported requirement ':fluents' (dvr supports :conditional-effects :equality "
            ":negative-preconditions :strips :typing)");
  EXPECT_EQ(error_of("(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?y)\n  :effect (q ?y)))"),
            "d.pddl:3:12: unknown predicate 'q'");
  EXPECT_EQ(error_of("(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?y) :effect (p ?y ?y)))"),
            "d.pddl:2:38: predicate 'p': expected 1 arguments, got 2");
  EXPECT_EQ(error_of("(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?y) :effect (p ?z)))"),
            "d.pddl:2:41: variable '?z' is not a parameter in scope");
  EXPECT_EQ(error_of("(define (domain x) (:types a)\n (:predicates (p ?x - b)))"), "d.pddl:2:18: unknown type 'b'");
  EXPECT_EQ(error_of("(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?y)\n  :precondition (or (p ?y) (p ?y)) :effect (p ?y)))"),
            "d.pddl:3:17: 'or' is not supported in conditions (dvr supports conjunctions of literals)");
  EXPECT_EQ(error_of("(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?y) :effect (p ?y)))\n; @split a :operator ?q"),
            "d.pddl:3:3: @split a: '?q' is not a parameter");
  EXPECT_EQ(error_of("(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?y) :effect (p ?y)))\n;@split a :operator"),
            "d.pddl:3:2: @split a: parameter '?y' is in neither part");
  EXPECT_EQ(error_of("(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?y) :effect (p ?y)))\n; @splitt a"),
            "d.pddl:3:3: unknown annotation '@splitt' (dvr knows @split)");
  EXPECT_EQ(error_of("(define (domain x) (:predicates (p ?x)) (:action a :parameters (?y) :effect (p ?y)) [)"),
            "d.pddl:1:85: unexpected character '[' in PDDL");
}

TEST(PddlReader, ProblemErrorsNameTheirLocation) {
  const std::string domain = kTiny;
  EXPECT_EQ(error_of(domain, "(define (problem p) (:domain other) (:goal (and)))"),
            "p.pddl:1:30: problem is for domain 'other' but the domain is 'tiny'");
  EXPECT_EQ(error_of(domain, "(define (problem p) (:domain tiny)\n (:objects l1 - light)\n (:init (on l2))\n (:goal (on l1)))"),
            "p.pddl:3:13: unknown object 'l2'");
  EXPECT_EQ(error_of(domain, "(define (problem p) (:domain tiny)\n (:objects l1 - light)\n (:init (wired main l1))\n (:goal (on l1)))"),
            "p.pddl:3:16: predicate 'wired' argument 1: expected an object of type light, got 'main' of type switch");
  EXPECT_EQ(error_of(domain, "(define (problem p) (:domain tiny)\n (:objects l1 - lamp)\n (:goal (on l1)))"),
            "p.pddl:2:12: unknown type 'lamp'");
  EXPECT_EQ(error_of(domain, "(define (problem p) (:domain tiny) (:objects main - switch) (:goal (and)))"),
            "p.pddl:1:46: object 'main' declared twice (or clashes with a domain constant)");
  EXPECT_EQ(error_of(domain, "(define (problem p) (:domain tiny) (:objects l1 - light))"),
            "p.pddl:1:1: problem has no (:goal ...)");
}

TEST(Grounding, ConditionalEffectsReadTheStateBeforeTheAction) {
  Domain d = parse_domain(kTiny, "tiny.pddl");
  Problem p = parse_problem(
      "(define (problem p) (:domain tiny) (:objects l1 l2 l3 - light)"
      " (:init (on l1) (wired l1 main) (wired l2 main) (wired l3 main) (broken l3))"
      " (:goal (and (on l2) (not (on l1)))))",
      "p.pddl", d);
  Task task = Task::ground(d, p);
  // Static predicates (wired, broken) are not state atoms; 'on' for three lights is.
  EXPECT_EQ(task.num_atoms(), 3);
  EXPECT_FALSE(task.is_goal(task.initial_state()));
  ActionId flip = task.find_action("(flip main)");
  std::vector<Word> next(task.words());
  task.apply(task.initial_state(), flip, next.data());
  // l1 toggled off, l2 toggled on, l3 broken: unchanged (off). Each toggle's two whens are read
  // in the state before the action, so l1 does not flip back on.
  EXPECT_EQ(task.describe_state(next.data()), std::vector<std::string>{"(on l2)"});
  EXPECT_TRUE(task.is_goal(next.data()));
  // Equality: (swap l1 l1) is never grounded; negative preconditions: swap needs (not (on ?b)).
  EXPECT_THROW(task.find_action("(swap l1 l1)"), core::InputError);
  ActionId swap = task.find_action("(swap l1 l2)");
  EXPECT_TRUE(task.is_applicable(task.initial_state(), swap));
  EXPECT_FALSE(task.is_applicable(next.data(), swap));
  // Goal (on l2), (not (on l1)): flip (conditional adds), swap(l1, l2), swap(l3, l2) add (on l2),
  // swap(l1, l3) deletes (on l1); swap(l2, l1), swap(l2, l3), swap(l3, l1) cannot help.
  EXPECT_EQ(task.num_actions(), 7u);
  EXPECT_EQ(task.goal_achievers().size(), 4u);
}

TEST(Grounding, PickPlaceHandoverFreesTheOtherArm) {
  Task task = domains::pick_place::make_task({"b1", "b2"}, "b1");
  // 2 arms x 2 boxes x 4 modes grasps + 2 arms x 2 boxes x 2 surfaces places.
  EXPECT_EQ(task.num_actions(), 16u + 8u);
  std::vector<Word> s1(task.words()), s2(task.words()), s3(task.words());
  task.apply(task.initial_state(), task.find_action("(grasp left b1 m2)"), s1.data());
  EXPECT_EQ(task.describe_state(s1.data()), (std::vector<std::string>{"(free right)", "(on b2 table)", "(holding left b1)"}));
  ActionId handover = task.find_action("(grasp right b1 m3)");
  ASSERT_TRUE(task.is_applicable(s1.data(), handover));
  task.apply(s1.data(), handover, s2.data());
  EXPECT_EQ(task.describe_state(s2.data()), (std::vector<std::string>{"(free left)", "(on b2 table)", "(holding right b1)"}));
  // Both arms may hold boxes at the same time.
  ActionId other = task.find_action("(grasp left b2 m1)");
  ASSERT_TRUE(task.is_applicable(s2.data(), other));
  task.apply(s2.data(), other, s3.data());
  EXPECT_EQ(task.describe_state(s3.data()), (std::vector<std::string>{"(holding right b1)", "(holding left b2)"}));
  EXPECT_FALSE(task.is_applicable(s3.data(), task.find_action("(grasp left b1 m1)")));
  std::vector<Word> s4(task.words());
  task.apply(s3.data(), task.find_action("(place right b1 goal)"), s4.data());
  EXPECT_TRUE(task.is_goal(s4.data()));
}

TEST(Grounding, OperatorAndObjectPartsFollowTheSplitAnnotation) {
  Task task = domains::pick_place::make_task({"b1", "b2"}, "b1");
  ActionId grasp = task.find_action("(GRASP  left b2 m3)");
  EXPECT_EQ(task.operator_part(grasp), (std::vector<std::string>{"left", "m3"}));
  EXPECT_EQ(task.object_part(grasp), std::vector<std::string>{"b2"});
  ActionId place = task.find_action("(place right b1 goal)");
  EXPECT_EQ(task.operator_part(place), std::vector<std::string>{"right"});
  EXPECT_EQ(task.object_part(place), (std::vector<std::string>{"b1", "goal"}));
  // One-hot positions: grasp x 2 arms x 4 modes + place x 2 arms.
  EXPECT_EQ(task.num_operator_keys(), 8 + 2);
  EXPECT_EQ(task.operator_key_name(task.operator_key(grasp)), "grasp left m3");
  EXPECT_EQ(task.operator_key(grasp), task.operator_key(task.find_action("(grasp left b1 m3)")));

  Task push = domains::pushing::make_task({{"o1", 3}}, "o1");
  ActionId p = push.find_action("(push hook_blade o1 o1_f2)");
  EXPECT_EQ(push.operator_part(p), std::vector<std::string>{"hook_blade"});
  EXPECT_EQ(push.object_part(p), (std::vector<std::string>{"o1", "o1_f2"}));
  EXPECT_EQ(push.num_operator_keys(), 1 + 2 + 1);  // grasp, push x 2 parts, final
}

TEST(ShippedDomains, FilesParseAndMatchTheEmbeddedCopies) {
  for (const std::string name : {"pick_place", "pushing"}) {
    const std::string path = dvr::testing::source_dir() + "/domains/" + name + "/domain.pddl";
    Domain d = load_domain_file(path);
    EXPECT_EQ(d.name, name);
    const std::string& embedded = name == "pick_place" ? domains::pick_place::domain_text() : domains::pushing::domain_text();
    EXPECT_EQ(core::read_file(path), embedded) << "reconfigure to refresh the embedded copy";
  }
}

TEST(ProblemGenerators, RejectBadNamesAndFaceCounts) {
  EXPECT_THROW(domains::pick_place::make_task({"B 1"}, "B 1"), core::InputError);
  EXPECT_THROW(domains::pick_place::make_task({"left"}, "left"), core::InputError);
  EXPECT_THROW(domains::pick_place::make_task({"b1", "b1"}, "b1"), core::InputError);
  EXPECT_THROW(domains::pick_place::make_task({"b1"}, "b2"), core::InputError);
  EXPECT_THROW(domains::pushing::make_task({{"o1", 0}}, "o1"), core::InputError);
  EXPECT_THROW(domains::pushing::make_task({{"hook", 4}}, "hook"), core::InputError);
}

}  // namespace
}  // namespace dvr::logic
