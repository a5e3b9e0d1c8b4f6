// A grounded planning task: the problem's objects substituted into the domain's operators.
// Fluent atoms get dense ids; a symbolic state is a bitset over them (`words()` 64-bit words).
// Static atoms (predicates no effect touches) and equality are decided while grounding, so
// ground actions carry only fluent precondition / effect masks. Successor semantics: conditional
// effects are evaluated in the state before the action; deletes apply before adds.
// Task::ground throws core::InputError for problems that do not fit their domain.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "logic/pddl.h"

namespace dvr::logic {

using AtomId = std::uint32_t;
using ActionId = std::uint32_t;
using Word = std::uint64_t;

class Task {
 public:
  static Task ground(const Domain& domain, const Problem& problem);

  const Domain& domain() const { return domain_; }
  const std::string& problem_name() const { return problem_name_; }

  // Objects: domain constants first, then the problem's objects.
  int num_objects() const { return static_cast<int>(object_names_.size()); }
  const std::string& object_name(int object) const { return object_names_.at(object); }

  int num_atoms() const { return static_cast<int>(atom_names_.size()); }
  const std::string& atom_name(AtomId atom) const { return atom_names_.at(atom); }
  int words() const { return words_; }

  std::size_t num_actions() const { return actions_.size(); }
  // "(grasp left b1 m2)"
  const std::string& action_name(ActionId action) const { return actions_.at(action).name; }
  const ActionSchema& schema(ActionId action) const { return domain_.actions[actions_.at(action).schema]; }
  int schema_index(ActionId action) const { return actions_.at(action).schema; }
  // Object indices of the arguments, in parameter order.
  const std::vector<int>& arguments(ActionId action) const { return actions_.at(action).args; }
  // The learned planner's split: names of the operator-part and object-part arguments.
  std::vector<std::string> operator_part(ActionId action) const;
  std::vector<std::string> object_part(ActionId action) const;
  // Dense index of (operator symbol, operator-part arguments): the one-hot position.
  int operator_key(ActionId action) const { return actions_.at(action).operator_key; }
  int num_operator_keys() const { return static_cast<int>(operator_key_names_.size()); }
  const std::string& operator_key_name(int key) const { return operator_key_names_.at(key); }
  // Looks an action up by its name ("(grasp left b1 m2)", case-insensitive); throws InputError.
  ActionId find_action(const std::string& name) const;

  const Word* initial_state() const { return initial_.data(); }
  bool is_goal(const Word* state) const;
  bool is_applicable(const Word* state, ActionId action) const;
  // out = successor of `state` by `action` (precondition not checked). out may not alias state.
  void apply(const Word* state, ActionId action, Word* out) const;
  // Appends every applicable action to `out` (cleared first), in action-id order.
  void applicable_actions(const Word* state, std::vector<ActionId>& out) const;
  // Actions that can turn a non-goal state into a goal state (they add a positive goal atom or
  // delete a negated one): the only ones worth testing for goal-reaching children.
  const std::vector<ActionId>& goal_achievers() const { return goal_achievers_; }
  // Names of the true atoms of `state`, for messages and traces.
  std::vector<std::string> describe_state(const Word* state) const;
  // True when the goal contains a static literal that is false: no state can satisfy it.
  bool goal_impossible() const { return goal_impossible_; }

 private:
  struct GroundAction {
    int schema = 0;
    std::vector<int> args;
    std::string name;
    int operator_key = 0;
    std::uint32_t masks = 0;        // offset into mask_words_: pre_pos, pre_neg, add, del
    std::uint32_t cond_begin = 0;   // conditional effects [cond_begin, cond_end) in conditionals_
    std::uint32_t cond_end = 0;
  };
  struct Conditional {
    std::uint32_t masks = 0;  // offset into mask_words_: cond_pos, cond_neg, add, del
  };

  Domain domain_;
  std::string problem_name_;
  std::vector<std::string> object_names_;
  std::vector<std::string> object_types_;
  std::vector<std::string> atom_names_;
  std::vector<std::string> operator_key_names_;
  int words_ = 1;
  std::vector<GroundAction> actions_;
  std::vector<Conditional> conditionals_;
  std::vector<Word> mask_words_;
  std::vector<Word> initial_;
  std::vector<Word> goal_pos_;
  std::vector<Word> goal_neg_;
  std::vector<ActionId> goal_achievers_;
  bool goal_impossible_ = false;

  friend class Grounder;
};

}  // namespace dvr::logic
