#include "logic/task.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

namespace dvr::logic {

namespace {

// A literal with its arguments compiled to slots: code >= 0 is a variable slot of the binding,
// code < 0 is the object -(code + 1).
struct CompiledLiteral {
  int predicate = -1;  // index into domain.predicates; -1 for equality
  bool positive = true;
  bool is_static = false;
  std::vector<int> args;
  int last_slot = -1;  // the highest variable slot used (-1: ground)
};

struct TmpConditional {
  std::vector<AtomId> pos, neg, add, del;
};

struct TmpAction {
  int schema = 0;
  std::vector<int> args;
  std::vector<AtomId> pre_pos, pre_neg, add, del;
  std::vector<TmpConditional> conditionals;
};

}  // namespace

class Grounder {
 public:
  Grounder(const Domain& domain, const Problem& problem, Task& task)
      : domain_(domain), problem_(problem), task_(task) {}

  void run() {
    task_.domain_ = domain_;
    task_.problem_name_ = problem_.name;
    for (const auto& c : domain_.constants) add_object(c);
    for (const auto& o : problem_.objects) add_object(o);
    for (std::size_t p = 0; p < domain_.predicates.size(); ++p) predicate_index_[domain_.predicates[p].name] = static_cast<int>(p);
    find_static_predicates();
    for (const auto& atom : problem_.init) {
      std::vector<int> key = ground_key(atom);
      if (is_static_[key[0]]) {
        static_true_.insert(key);
      } else {
        init_atoms_.push_back(intern(key));
      }
    }
    ground_goal();
    for (std::size_t s = 0; s < domain_.actions.size(); ++s) ground_schema(static_cast<int>(s));
    build_masks();
  }

 private:
  void add_object(const TypedName& o) {
    object_index_[o.name] = static_cast<int>(task_.object_names_.size());
    task_.object_names_.push_back(o.name);
    task_.object_types_.push_back(o.type);
  }

  void find_static_predicates() {
    is_static_.assign(domain_.predicates.size(), true);
    for (const auto& a : domain_.actions) {
      for (const auto& clause : a.effects) {
        for (const auto& lit : clause.literals) is_static_[predicate_index_.at(lit.atom.predicate)] = false;
      }
    }
  }

  std::vector<int> ground_key(const AtomExpr& atom) const {
    std::vector<int> key{predicate_index_.at(atom.predicate)};
    for (const auto& t : atom.args) key.push_back(object_index_.at(t.name));
    return key;
  }

  AtomId intern(const std::vector<int>& key) {
    auto it = atom_ids_.find(key);
    if (it != atom_ids_.end()) return it->second;
    AtomId id = static_cast<AtomId>(task_.atom_names_.size());
    std::string name = "(" + domain_.predicates[key[0]].name;
    for (std::size_t i = 1; i < key.size(); ++i) name += " " + task_.object_names_[key[i]];
    task_.atom_names_.push_back(name + ")");
    atom_ids_.emplace(key, id);
    return id;
  }

  void ground_goal() {
    for (const auto& lit : problem_.goal) {
      if (lit.is_equality()) {
        bool same = lit.atom.args[0].name == lit.atom.args[1].name;
        if (same != lit.positive) task_.goal_impossible_ = true;
        continue;
      }
      std::vector<int> key = ground_key(lit.atom);
      if (is_static_[key[0]]) {
        if ((static_true_.count(key) != 0) != lit.positive) task_.goal_impossible_ = true;
        continue;
      }
      (lit.positive ? goal_pos_ : goal_neg_).push_back(intern(key));
    }
  }

  std::vector<int> objects_of_type(const std::string& type) const {
    std::vector<int> out;
    for (std::size_t o = 0; o < task_.object_types_.size(); ++o) {
      if (domain_.is_subtype(task_.object_types_[o], type)) out.push_back(static_cast<int>(o));
    }
    return out;
  }

  CompiledLiteral compile(const Literal& lit, const std::vector<std::string>& slots) const {
    CompiledLiteral c;
    c.positive = lit.positive;
    if (!lit.is_equality()) {
      c.predicate = predicate_index_.at(lit.atom.predicate);
      c.is_static = is_static_[c.predicate];
    }
    for (const auto& t : lit.atom.args) {
      if (t.is_variable) {
        int slot = -1;
        // Innermost binding wins (forall variables shadow parameters).
        for (int s = static_cast<int>(slots.size()) - 1; s >= 0; --s) {
          if (slots[s] == t.name) {
            slot = s;
            break;
          }
        }
        if (slot < 0) throw core::InputError(t.where, "variable '" + t.name + "' is not in scope");
        c.args.push_back(slot);
        c.last_slot = std::max(c.last_slot, slot);
      } else {
        c.args.push_back(-(object_index_.at(t.name) + 1));
      }
    }
    return c;
  }

  static int object_of(int code, const std::vector<int>& binding) { return code >= 0 ? binding[code] : -(code + 1); }

  // For static and equality literals: does it hold under `binding`?
  bool holds_statically(const CompiledLiteral& c, const std::vector<int>& binding) const {
    if (c.predicate < 0) {
      bool same = object_of(c.args[0], binding) == object_of(c.args[1], binding);
      return same == c.positive;
    }
    std::vector<int> key{c.predicate};
    for (int code : c.args) key.push_back(object_of(code, binding));
    return (static_true_.count(key) != 0) == c.positive;
  }

  AtomId fluent_atom(const CompiledLiteral& c, const std::vector<int>& binding) {
    std::vector<int> key{c.predicate};
    for (int code : c.args) key.push_back(object_of(code, binding));
    return intern(key);
  }

  struct CompiledClause {
    std::vector<std::vector<int>> forall_domains;  // objects per forall variable
    std::vector<CompiledLiteral> condition;
    std::vector<CompiledLiteral> literals;
  };

  void ground_schema(int schema_index) {
    const ActionSchema& schema = domain_.actions[schema_index];
    std::vector<std::string> slots;
    for (const auto& p : schema.params) slots.push_back(p.name);
    const int k = static_cast<int>(slots.size());
    std::vector<std::vector<int>> candidates;
    for (const auto& p : schema.params) candidates.push_back(objects_of_type(p.type));
    std::vector<CompiledLiteral> pre;
    for (const auto& lit : schema.precondition) pre.push_back(compile(lit, slots));
    std::vector<CompiledClause> clauses;
    for (const auto& clause : schema.effects) {
      std::vector<std::string> inner = slots;
      CompiledClause cc;
      for (const auto& v : clause.forall_vars) {
        inner.push_back(v.name);
        cc.forall_domains.push_back(objects_of_type(v.type));
      }
      for (const auto& lit : clause.condition) cc.condition.push_back(compile(lit, inner));
      for (const auto& lit : clause.literals) cc.literals.push_back(compile(lit, inner));
      clauses.push_back(std::move(cc));
    }
    std::vector<int> binding(k, -1);
    // Static / equality literals are checked as soon as their last variable is bound.
    auto statically_ok = [&](int depth) {
      for (const auto& c : pre) {
        if ((c.is_static || c.predicate < 0) && c.last_slot == depth && !holds_statically(c, binding)) return false;
      }
      return true;
    };
    if (!statically_ok(-1)) return;
    std::vector<int> cursor(k, 0);
    int depth = 0;
    if (k == 0) {
      emit(schema_index, binding, pre, clauses);
      return;
    }
    // Iterative odometer over the candidate lists with early rejection.
    while (depth >= 0) {
      if (cursor[depth] >= static_cast<int>(candidates[depth].size())) {
        cursor[depth] = 0;
        --depth;
        if (depth >= 0) ++cursor[depth];
        continue;
      }
      binding[depth] = candidates[depth][cursor[depth]];
      if (!statically_ok(depth)) {
        ++cursor[depth];
        continue;
      }
      if (depth + 1 == k) {
        emit(schema_index, binding, pre, clauses);
        ++cursor[depth];
      } else {
        ++depth;
      }
    }
  }

  void emit(int schema_index, const std::vector<int>& binding, const std::vector<CompiledLiteral>& pre,
            const std::vector<CompiledClause>& clauses) {
    TmpAction a;
    a.schema = schema_index;
    a.args = binding;
    for (const auto& c : pre) {
      if (c.is_static || c.predicate < 0) continue;
      (c.positive ? a.pre_pos : a.pre_neg).push_back(fluent_atom(c, binding));
    }
    for (AtomId p : a.pre_pos) {
      if (std::find(a.pre_neg.begin(), a.pre_neg.end(), p) != a.pre_neg.end()) return;  // never applicable
    }
    for (const auto& clause : clauses) {
      std::vector<int> inner = binding;
      const std::size_t nvars = clause.forall_domains.size();
      inner.resize(binding.size() + nvars, -1);
      std::vector<std::size_t> cursor(nvars, 0);
      bool empty_domain = false;
      for (const auto& d : clause.forall_domains) empty_domain = empty_domain || d.empty();
      if (empty_domain) continue;
      for (;;) {
        for (std::size_t v = 0; v < nvars; ++v) inner[binding.size() + v] = clause.forall_domains[v][cursor[v]];
        ground_clause(clause, inner, a);
        std::size_t v = 0;
        while (v < nvars && ++cursor[v] == clause.forall_domains[v].size()) cursor[v++] = 0;
        if (v == nvars) break;
      }
    }
    tmp_actions_.push_back(std::move(a));
  }

  void ground_clause(const CompiledClause& clause, const std::vector<int>& binding, TmpAction& a) {
    TmpConditional cond;
    for (const auto& c : clause.condition) {
      if (c.is_static || c.predicate < 0) {
        if (!holds_statically(c, binding)) return;
        continue;
      }
      (c.positive ? cond.pos : cond.neg).push_back(fluent_atom(c, binding));
    }
    for (AtomId p : cond.pos) {
      if (std::find(cond.neg.begin(), cond.neg.end(), p) != cond.neg.end()) return;  // never fires
    }
    const bool unconditional = cond.pos.empty() && cond.neg.empty();
    for (const auto& c : clause.literals) {
      AtomId atom = fluent_atom(c, binding);
      if (unconditional) {
        (c.positive ? a.add : a.del).push_back(atom);
      } else {
        (c.positive ? cond.add : cond.del).push_back(atom);
      }
    }
    if (!unconditional) a.conditionals.push_back(std::move(cond));
  }

  void build_masks() {
    const int n = task_.num_atoms();
    const int w = std::max(1, (n + 63) / 64);
    task_.words_ = w;
    auto push_mask = [&](const std::vector<AtomId>& atoms) {
      std::size_t at = task_.mask_words_.size();
      task_.mask_words_.resize(at + w, 0);
      for (AtomId id : atoms) task_.mask_words_[at + id / 64] |= Word{1} << (id % 64);
    };
    auto make_mask = [&](const std::vector<AtomId>& atoms) {
      std::vector<Word> m(w, 0);
      for (AtomId id : atoms) m[id / 64] |= Word{1} << (id % 64);
      return m;
    };
    task_.initial_ = make_mask(init_atoms_);
    task_.goal_pos_ = make_mask(goal_pos_);
    task_.goal_neg_ = make_mask(goal_neg_);
    std::map<std::string, int> keys;
    for (auto& t : tmp_actions_) {
      Task::GroundAction g;
      g.schema = t.schema;
      g.args = t.args;
      const ActionSchema& schema = domain_.actions[t.schema];
      g.name = "(" + schema.name;
      for (int o : t.args) g.name += " " + task_.object_names_[o];
      g.name += ")";
      std::string key = schema.name;
      for (int p : schema.operator_params) key += " " + task_.object_names_[t.args[p]];
      auto it = keys.find(key);
      if (it == keys.end()) {
        it = keys.emplace(key, static_cast<int>(task_.operator_key_names_.size())).first;
        task_.operator_key_names_.push_back(key);
      }
      g.operator_key = it->second;
      g.masks = static_cast<std::uint32_t>(task_.mask_words_.size());
      push_mask(t.pre_pos);
      push_mask(t.pre_neg);
      push_mask(t.add);
      push_mask(t.del);
      g.cond_begin = static_cast<std::uint32_t>(task_.conditionals_.size());
      bool achieves = false;
      auto touches_goal = [&](const std::vector<AtomId>& add, const std::vector<AtomId>& del) {
        for (AtomId id : add) achieves = achieves || std::find(goal_pos_.begin(), goal_pos_.end(), id) != goal_pos_.end();
        for (AtomId id : del) achieves = achieves || std::find(goal_neg_.begin(), goal_neg_.end(), id) != goal_neg_.end();
      };
      touches_goal(t.add, t.del);
      for (const auto& c : t.conditionals) {
        Task::Conditional tc;
        tc.masks = static_cast<std::uint32_t>(task_.mask_words_.size());
        push_mask(c.pos);
        push_mask(c.neg);
        push_mask(c.add);
        push_mask(c.del);
        task_.conditionals_.push_back(tc);
        touches_goal(c.add, c.del);
      }
      g.cond_end = static_cast<std::uint32_t>(task_.conditionals_.size());
      if (achieves) task_.goal_achievers_.push_back(static_cast<ActionId>(task_.actions_.size()));
      task_.actions_.push_back(std::move(g));
    }
  }

  const Domain& domain_;
  const Problem& problem_;
  Task& task_;
  std::map<std::string, int> object_index_;
  std::map<std::string, int> predicate_index_;
  std::vector<bool> is_static_;
  std::set<std::vector<int>> static_true_;
  std::map<std::vector<int>, AtomId> atom_ids_;
  std::vector<AtomId> init_atoms_, goal_pos_, goal_neg_;
  std::vector<TmpAction> tmp_actions_;
};

Task Task::ground(const Domain& domain, const Problem& problem) {
  if (problem.domain_name != domain.name) {
    throw core::InputError(core::InputLocation{problem.file, 0, 0, ""},
                           "problem is for domain '" + problem.domain_name + "', not '" + domain.name + "'");
  }
  Task task;
  Grounder(domain, problem, task).run();
  return task;
}

std::vector<std::string> Task::operator_part(ActionId action) const {
  const GroundAction& g = actions_.at(action);
  std::vector<std::string> out;
  for (int p : domain_.actions[g.schema].operator_params) out.push_back(object_names_[g.args[p]]);
  return out;
}

std::vector<std::string> Task::object_part(ActionId action) const {
  const GroundAction& g = actions_.at(action);
  std::vector<std::string> out;
  for (int p : domain_.actions[g.schema].object_params) out.push_back(object_names_[g.args[p]]);
  return out;
}

ActionId Task::find_action(const std::string& name) const {
  std::string normal;
  for (char c : name) {
    char l = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (std::isspace(static_cast<unsigned char>(l))) {
      if (!normal.empty() && normal.back() != ' ' && normal.back() != '(') normal += ' ';
    } else {
      if (l == ')' && !normal.empty() && normal.back() == ' ') normal.pop_back();
      normal += l;
    }
  }
  for (std::size_t a = 0; a < actions_.size(); ++a) {
    if (actions_[a].name == normal) return static_cast<ActionId>(a);
  }
  throw core::InputError(core::InputLocation{}, "unknown ground action '" + name + "' in problem '" + problem_name_ + "'");
}

bool Task::is_goal(const Word* state) const {
  if (goal_impossible_) return false;
  for (int i = 0; i < words_; ++i) {
    if ((state[i] & goal_pos_[i]) != goal_pos_[i] || (state[i] & goal_neg_[i]) != 0) return false;
  }
  return true;
}

bool Task::is_applicable(const Word* state, ActionId action) const {
  const Word* m = mask_words_.data() + actions_[action].masks;
  const int w = words_;
  for (int i = 0; i < w; ++i) {
    if ((state[i] & m[i]) != m[i] || (state[i] & m[w + i]) != 0) return false;
  }
  return true;
}

void Task::apply(const Word* state, ActionId action, Word* out) const {
  const GroundAction& g = actions_[action];
  const Word* m = mask_words_.data() + g.masks;
  const int w = words_;
  if (g.cond_begin == g.cond_end) {
    for (int i = 0; i < w; ++i) out[i] = (state[i] & ~m[3 * w + i]) | m[2 * w + i];
    return;
  }
  // Conditions read the state before the action, so collect all fired effects first.
  for (int i = 0; i < w; ++i) out[i] = state[i] & ~m[3 * w + i];
  Word add_buffer[8];
  std::vector<Word> add_heap;
  Word* add = add_buffer;
  if (w > 8) {
    add_heap.assign(w, 0);
    add = add_heap.data();
  }
  for (int i = 0; i < w; ++i) add[i] = m[2 * w + i];
  for (std::uint32_t c = g.cond_begin; c < g.cond_end; ++c) {
    const Word* cm = mask_words_.data() + conditionals_[c].masks;
    bool fires = true;
    for (int i = 0; i < w && fires; ++i) fires = (state[i] & cm[i]) == cm[i] && (state[i] & cm[w + i]) == 0;
    if (!fires) continue;
    for (int i = 0; i < w; ++i) {
      out[i] &= ~cm[3 * w + i];
      add[i] |= cm[2 * w + i];
    }
  }
  for (int i = 0; i < w; ++i) out[i] |= add[i];
}

void Task::applicable_actions(const Word* state, std::vector<ActionId>& out) const {
  out.clear();
  for (std::size_t a = 0; a < actions_.size(); ++a) {
    if (is_applicable(state, static_cast<ActionId>(a))) out.push_back(static_cast<ActionId>(a));
  }
}

std::vector<std::string> Task::describe_state(const Word* state) const {
  std::vector<std::string> out;
  for (int a = 0; a < num_atoms(); ++a) {
    if (state[a / 64] >> (a % 64) & 1) out.push_back(atom_names_[a]);
  }
  return out;
}

}  // namespace dvr::logic
