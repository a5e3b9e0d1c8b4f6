// PDDL domains and problems as read from files (before grounding). Supported: :strips, :typing,
// :negative-preconditions, :equality, :conditional-effects (forall / when in effects), constants.
// Preconditions, when-conditions and goals are conjunctions of literals (atoms, negated atoms,
// (= a b), (not (= a b))). parse_domain / parse_problem throw core::InputError naming
// file:line:column and what was expected versus found.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/error.h"

namespace dvr::logic {

struct TypedName {
  std::string name;
  std::string type;  // "object" when untyped
  core::InputLocation where;
};

// A variable ("?x") or a constant / object name inside an atom.
struct Term {
  std::string name;
  bool is_variable = false;
  core::InputLocation where;
};

struct AtomExpr {
  std::string predicate;  // "=" for equality
  std::vector<Term> args;
  core::InputLocation where;
};

struct Literal {
  bool positive = true;
  AtomExpr atom;
  bool is_equality() const { return atom.predicate == "="; }
};

// A flattened effect: for all `forall_vars`, when every literal of `condition` holds in the
// state before the action, apply `literals` (positive: add, negative: delete).
struct EffectClause {
  std::vector<TypedName> forall_vars;
  std::vector<Literal> condition;
  std::vector<Literal> literals;
};

struct PredicateDecl {
  std::string name;
  std::vector<TypedName> params;
  core::InputLocation where;
};

struct ActionSchema {
  std::string name;
  std::vector<TypedName> params;
  std::vector<Literal> precondition;
  std::vector<EffectClause> effects;
  // The split used by the learned planner: parameter indices of the operator part (one-hot
  // encoded together with the operator symbol) and of the object part (rendered as images).
  // Declared by a ";; @split" annotation; without one every parameter is in the object part.
  std::vector<int> operator_params;
  std::vector<int> object_params;
  core::InputLocation where;
};

struct Domain {
  std::string name;
  std::string file;
  std::vector<std::string> requirements;
  std::map<std::string, std::string> type_parent;  // every declared type -> its parent
  std::vector<TypedName> constants;
  std::vector<PredicateDecl> predicates;
  std::vector<ActionSchema> actions;

  const PredicateDecl* find_predicate(const std::string& name) const;
  const ActionSchema* find_action(const std::string& name) const;
  // True when `type` equals `ancestor` or descends from it ("object" is everyone's ancestor).
  bool is_subtype(const std::string& type, const std::string& ancestor) const;
};

struct Problem {
  std::string name;
  std::string domain_name;
  std::string file;
  std::vector<TypedName> objects;
  std::vector<AtomExpr> init;
  std::vector<Literal> goal;
};

// `source_name` is used in error messages and locations (usually the path as given).
Domain parse_domain(const std::string& text, const std::string& source_name);
Problem parse_problem(const std::string& text, const std::string& source_name, const Domain& domain);
Domain load_domain_file(const std::string& path);
Problem load_problem_file(const std::string& path, const Domain& domain);

}  // namespace dvr::logic
