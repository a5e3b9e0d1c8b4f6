#include "logic/pddl.h"

#include <algorithm>
#include <set>

#include "core/atomic_file.h"
#include "logic/sexpr.h"

namespace dvr::logic {
namespace {

[[noreturn]] void fail(const core::InputLocation& where, const std::string& message) {
  throw core::InputError(where, message);
}

const std::set<std::string>& supported_requirements() {
  static const std::set<std::string> kSupported = {":strips", ":typing", ":negative-preconditions",
                                                   ":equality", ":conditional-effects"};
  return kSupported;
}

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : " ") + n;
  return out;
}

bool is_name(const std::string& s) {
  return !s.empty() && s[0] != '?' && s[0] != ':' && s != "-" && s != "=";
}

const SExpr& expect_list(const SExpr& e, const std::string& what) {
  if (!e.is_list) fail(e.where, core::expected_got(what, e.describe()));
  return e;
}

const std::string& expect_name(const SExpr& e, const std::string& what) {
  if (e.is_list || !is_name(e.symbol)) fail(e.where, core::expected_got(what, e.describe()));
  return e.symbol;
}

// "a b - t c" -> (a:t) (b:t) (c:object). `variables` demands "?x" names, else plain names.
std::vector<TypedName> parse_typed_list(const std::vector<SExpr>& items, std::size_t begin,
                                        bool variables, const std::string& what) {
  std::vector<TypedName> out;
  std::size_t untyped_from = 0;
  for (std::size_t i = begin; i < items.size(); ++i) {
    const SExpr& e = items[i];
    if (e.is_symbol("-")) {
      if (i + 1 >= items.size()) fail(e.where, "expected a type name after '-', got the end of the list");
      const SExpr& t = items[i + 1];
      if (t.is_list) {
        if (!t.items.empty() && t.items[0].is_symbol("either")) {
          fail(t.where, "(either ...) types are not supported by dvr's PDDL reader");
        }
        fail(t.where, core::expected_got("a type name", t.describe()));
      }
      expect_name(t, "a type name");
      if (untyped_from == out.size()) fail(e.where, "'-' without a name before it");
      for (std::size_t k = untyped_from; k < out.size(); ++k) out[k].type = t.symbol;
      untyped_from = out.size();
      ++i;
      continue;
    }
    if (e.is_list) fail(e.where, core::expected_got(what, e.describe()));
    bool is_var = !e.symbol.empty() && e.symbol[0] == '?';
    if (variables && (!is_var || e.symbol.size() < 2)) {
      fail(e.where, core::expected_got("a variable such as ?x", e.describe()));
    }
    if (!variables && !is_name(e.symbol)) fail(e.where, core::expected_got(what, e.describe()));
    out.push_back(TypedName{e.symbol, "object", e.where});
  }
  return out;
}

// Checks "(define (<kind> NAME) sections...)" as the only top-level expression of a file and
// returns it with NAME read into `name`.
const SExpr& read_define(const SExprDocument& doc, const std::string& file, const std::string& kind,
                         std::string* name) {
  const std::string shape = "(define (" + kind + " NAME) ...)";
  if (doc.top.size() != 1) {
    core::InputLocation where{file, 0, 0, ""};
    if (doc.top.size() > 1) where = doc.top[1].where;
    fail(where, core::expected_got("exactly one " + shape, std::to_string(doc.top.size()) + " top-level expressions"));
  }
  const SExpr& def = doc.top[0];
  expect_list(def, shape);
  if (def.items.size() < 2 || !def.items[0].is_symbol("define")) fail(def.where, core::expected_got(shape, def.describe()));
  const SExpr& head = def.items[1];
  if (!head.is_list || head.items.size() != 2 || !head.items[0].is_symbol(kind.c_str())) {
    fail(head.where, core::expected_got("(" + kind + " NAME)", head.describe()));
  }
  *name = expect_name(head.items[1], "a " + kind + " name");
  return def;
}

class DomainReader {
 public:
  DomainReader(const std::string& file) { domain_.file = file; }

  Domain read(const SExprDocument& doc) {
    const SExpr& def = read_define(doc, domain_.file, "domain", &domain_.name);
    for (std::size_t i = 2; i < def.items.size(); ++i) read_section(expect_list(def.items[i], "a (:section ...)"));
    for (const auto& note : doc.annotations) read_annotation(note);
    return std::move(domain_);
  }

 private:
  void read_section(const SExpr& s) {
    if (s.items.empty() || s.items[0].is_list) fail(s.where, core::expected_got("a (:section ...)", s.describe()));
    const std::string& key = s.items[0].symbol;
    if (key == ":requirements") {
      for (std::size_t i = 1; i < s.items.size(); ++i) {
        const SExpr& r = s.items[i];
        if (r.is_list || supported_requirements().count(r.symbol) == 0) {
          fail(r.where, "unsupported requirement " + r.describe() + " (dvr supports " +
                            joined(supported_requirements()) + ")");
        }
        domain_.requirements.push_back(r.symbol);
      }
    } else if (key == ":types") {
      read_types(s);
    } else if (key == ":constants") {
      for (auto& c : parse_typed_list(s.items, 1, false, "a constant name")) {
        require_type(c.type, c.where);
        for (const auto& other : domain_.constants) {
          if (other.name == c.name) fail(c.where, "constant '" + c.name + "' declared twice");
        }
        domain_.constants.push_back(c);
      }
    } else if (key == ":predicates") {
      for (std::size_t i = 1; i < s.items.size(); ++i) {
        const SExpr& p = expect_list(s.items[i], "a predicate declaration (name ?x - type ...)");
        if (p.items.empty()) fail(p.where, "empty predicate declaration");
        PredicateDecl decl;
        decl.name = expect_name(p.items[0], "a predicate name");
        decl.where = p.where;
        if (decl.name == "=") fail(p.where, "'=' is built in and cannot be declared");
        if (domain_.find_predicate(decl.name)) fail(p.where, "predicate '" + decl.name + "' declared twice");
        decl.params = parse_typed_list(p.items, 1, true, "a variable");
        for (const auto& v : decl.params) require_type(v.type, v.where);
        domain_.predicates.push_back(std::move(decl));
      }
    } else if (key == ":action") {
      read_action(s);
    } else {
      fail(s.items[0].where, "unsupported domain section '" + key +
                                 "' (expected :requirements, :types, :constants, :predicates or :action)");
    }
  }

  void read_types(const SExpr& s) {
    for (auto& t : parse_typed_list(s.items, 1, false, "a type name")) {
      if (t.name == "object") fail(t.where, "'object' is the built-in root type and cannot be redeclared");
      if (domain_.type_parent.count(t.name) && domain_.type_parent[t.name] != t.type) {
        fail(t.where, "type '" + t.name + "' declared twice with different parents");
      }
      domain_.type_parent[t.name] = t.type;
    }
    // Parents that are only mentioned as parents are implicitly types of their own.
    std::vector<std::string> implicit;
    for (const auto& kv : domain_.type_parent) {
      if (kv.second != "object" && !domain_.type_parent.count(kv.second)) implicit.push_back(kv.second);
    }
    for (const auto& name : implicit) domain_.type_parent[name] = "object";
    for (const auto& kv : domain_.type_parent) {
      std::string t = kv.first;
      for (std::size_t steps = 0; t != "object"; ++steps) {
        if (steps > domain_.type_parent.size()) fail(s.where, "the type hierarchy has a cycle through '" + kv.first + "'");
        t = domain_.type_parent[t];
      }
    }
  }

  void require_type(const std::string& type, const core::InputLocation& where) const {
    if (type != "object" && !domain_.type_parent.count(type)) fail(where, "unknown type '" + type + "'");
  }

  struct Scope {
    std::vector<TypedName> vars;
    const TypedName* find(const std::string& name) const {
      for (auto it = vars.rbegin(); it != vars.rend(); ++it) {
        if (it->name == name) return &*it;
      }
      return nullptr;
    }
  };

  std::string term_type(const Term& t, const Scope& scope) const {
    if (t.is_variable) {
      const TypedName* v = scope.find(t.name);
      if (!v) fail(t.where, "variable '" + t.name + "' is not a parameter in scope");
      return v->type;
    }
    for (const auto& c : domain_.constants) {
      if (c.name == t.name) return c.type;
    }
    fail(t.where, "unknown constant '" + t.name + "' (a domain can only name its own constants)");
  }

  bool compatible(const std::string& a, const std::string& b) const {
    return domain_.is_subtype(a, b) || domain_.is_subtype(b, a);
  }

  AtomExpr read_atom(const SExpr& e, const Scope& scope) const {
    if (!e.is_list || e.items.empty() || e.items[0].is_list) {
      fail(e.where, core::expected_got("an atom (predicate args...)", e.describe()));
    }
    AtomExpr atom;
    atom.predicate = e.items[0].symbol;
    atom.where = e.where;
    for (std::size_t i = 1; i < e.items.size(); ++i) {
      const SExpr& a = e.items[i];
      if (a.is_list) fail(a.where, core::expected_got("a variable or constant", a.describe()));
      Term t{a.symbol, a.symbol[0] == '?', a.where};
      if (!t.is_variable && !is_name(t.name)) fail(a.where, core::expected_got("a variable or constant", a.describe()));
      atom.args.push_back(t);
    }
    std::vector<std::string> types;
    for (const auto& t : atom.args) types.push_back(term_type(t, scope));
    if (atom.predicate == "=") {
      if (atom.args.size() != 2) fail(e.where, core::expected_got("(= a b) with 2 arguments", std::to_string(atom.args.size())));
      return atom;
    }
    const PredicateDecl* decl = domain_.find_predicate(atom.predicate);
    if (!decl) fail(e.items[0].where, "unknown predicate '" + atom.predicate + "'");
    if (decl->params.size() != atom.args.size()) {
      fail(e.where, "predicate '" + atom.predicate + "': " +
                        core::expected_got(std::to_string(decl->params.size()) + " arguments",
                                           std::to_string(atom.args.size())));
    }
    for (std::size_t i = 0; i < types.size(); ++i) {
      if (!compatible(types[i], decl->params[i].type)) {
        fail(atom.args[i].where, "predicate '" + atom.predicate + "' argument " + std::to_string(i + 1) +
                                     ": " + core::expected_got("type " + decl->params[i].type, types[i]));
      }
    }
    return atom;
  }

  // Conjunction of literals: (), (and ...), (not atom), atom.
  void read_condition(const SExpr& e, const Scope& scope, std::vector<Literal>& out) const {
    if (!e.is_list) fail(e.where, core::expected_got("a condition", e.describe()));
    if (e.items.empty()) return;
    if (e.items[0].is_symbol("and")) {
      for (std::size_t i = 1; i < e.items.size(); ++i) read_condition(e.items[i], scope, out);
      return;
    }
    if (e.items[0].is_symbol("not")) {
      if (e.items.size() != 2) fail(e.where, core::expected_got("(not ATOM)", e.describe()));
      out.push_back(Literal{false, read_atom(e.items[1], scope)});
      return;
    }
    for (const char* op : {"or", "imply", "exists", "forall", "when"}) {
      if (e.items[0].is_symbol(op)) {
        fail(e.where, std::string("'") + op +
                          "' is not supported in conditions (dvr supports conjunctions of literals)");
      }
    }
    out.push_back(Literal{true, read_atom(e, scope)});
  }

  void read_effect(const SExpr& e, Scope& scope, EffectClause context, std::vector<EffectClause>& out) const {
    if (!e.is_list) fail(e.where, core::expected_got("an effect", e.describe()));
    if (e.items.empty()) return;
    const SExpr& head = e.items[0];
    if (head.is_symbol("and")) {
      for (std::size_t i = 1; i < e.items.size(); ++i) read_effect(e.items[i], scope, context, out);
      return;
    }
    if (head.is_symbol("forall")) {
      if (e.items.size() != 3 || !e.items[1].is_list) fail(e.where, core::expected_got("(forall (?x - type) EFFECT)", e.describe()));
      auto vars = parse_typed_list(e.items[1].items, 0, true, "a variable");
      std::size_t mark = scope.vars.size();
      for (const auto& v : vars) {
        require_type(v.type, v.where);
        scope.vars.push_back(v);
        context.forall_vars.push_back(v);
      }
      read_effect(e.items[2], scope, context, out);
      scope.vars.resize(mark);
      return;
    }
    if (head.is_symbol("when")) {
      if (e.items.size() != 3) fail(e.where, core::expected_got("(when CONDITION EFFECT)", e.describe()));
      read_condition(e.items[1], scope, context.condition);
      read_effect(e.items[2], scope, context, out);
      return;
    }
    Literal lit;
    if (head.is_symbol("not")) {
      if (e.items.size() != 2) fail(e.where, core::expected_got("(not ATOM)", e.describe()));
      lit = Literal{false, read_atom(e.items[1], scope)};
    } else {
      lit = Literal{true, read_atom(e, scope)};
    }
    if (lit.is_equality()) fail(e.where, "'=' cannot be an effect");
    // Consecutive literals with the same context share one clause.
    if (!out.empty() && out.back().forall_vars.size() == context.forall_vars.size() &&
        out.back().condition.size() == context.condition.size() && context.forall_vars.empty() &&
        context.condition.empty()) {
      out.back().literals.push_back(lit);
      return;
    }
    context.literals.push_back(lit);
    out.push_back(std::move(context));
  }

  void read_action(const SExpr& s) {
    ActionSchema action;
    action.where = s.where;
    if (s.items.size() < 2) fail(s.where, "expected an action name after :action");
    action.name = expect_name(s.items[1], "an action name");
    if (domain_.find_action(action.name)) fail(s.items[1].where, "action '" + action.name + "' declared twice");
    Scope scope;
    bool seen_params = false;
    const SExpr* pre = nullptr;
    const SExpr* eff = nullptr;
    for (std::size_t i = 2; i < s.items.size(); i += 2) {
      const SExpr& key = s.items[i];
      if (key.is_list) fail(key.where, core::expected_got(":parameters, :precondition or :effect", key.describe()));
      if (i + 1 >= s.items.size()) fail(key.where, "missing value after " + key.symbol);
      const SExpr& value = s.items[i + 1];
      if (key.symbol == ":parameters") {
        action.params = parse_typed_list(expect_list(value, "a parameter list").items, 0, true, "a variable");
        for (std::size_t a = 0; a < action.params.size(); ++a) {
          require_type(action.params[a].type, action.params[a].where);
          for (std::size_t b = 0; b < a; ++b) {
            if (action.params[a].name == action.params[b].name) {
              fail(action.params[a].where, "parameter '" + action.params[a].name + "' declared twice");
            }
          }
        }
        seen_params = true;
      } else if (key.symbol == ":precondition") {
        pre = &value;
      } else if (key.symbol == ":effect") {
        eff = &value;
      } else {
        fail(key.where, core::expected_got(":parameters, :precondition or :effect", key.describe()));
      }
    }
    (void)seen_params;
    scope.vars = action.params;
    if (pre) read_condition(*pre, scope, action.precondition);
    if (!eff) fail(s.where, "action '" + action.name + "' has no :effect");
    read_effect(*eff, scope, EffectClause{}, action.effects);
    for (int p = 0; p < static_cast<int>(action.params.size()); ++p) action.object_params.push_back(p);
    domain_.actions.push_back(std::move(action));
  }

  // ";; @split OPERATOR :operator ?a ?m :object ?b"
  void read_annotation(const Annotation& note) {
    std::vector<std::string> words;
    std::string word;
    for (char c : note.text + " ") {
      if (c == ' ' || c == '\t') {
        if (!word.empty()) words.push_back(word);
        word.clear();
      } else {
        word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      }
    }
    if (words[0] != "@split") fail(note.where, "unknown annotation '" + words[0] + "' (dvr knows @split)");
    const std::string usage = "@split OPERATOR :operator ?params... :object ?params...";
    if (words.size() < 2) fail(note.where, core::expected_got(usage, note.text));
    ActionSchema* action = nullptr;
    for (auto& a : domain_.actions) {
      if (a.name == words[1]) action = &a;
    }
    if (!action) fail(note.where, "@split names unknown action '" + words[1] + "'");
    std::vector<int> op_part, obj_part;
    std::vector<int>* into = nullptr;
    std::vector<bool> seen(action->params.size(), false);
    for (std::size_t i = 2; i < words.size(); ++i) {
      if (words[i] == ":operator") {
        into = &op_part;
      } else if (words[i] == ":object") {
        into = &obj_part;
      } else {
        if (!into) fail(note.where, core::expected_got(usage, note.text));
        int index = -1;
        for (std::size_t p = 0; p < action->params.size(); ++p) {
          if (action->params[p].name == words[i]) index = static_cast<int>(p);
        }
        if (index < 0) fail(note.where, "@split " + action->name + ": '" + words[i] + "' is not a parameter");
        if (seen[index]) fail(note.where, "@split " + action->name + ": '" + words[i] + "' listed twice");
        seen[index] = true;
        into->push_back(index);
      }
    }
    for (std::size_t p = 0; p < seen.size(); ++p) {
      if (!seen[p]) fail(note.where, "@split " + action->name + ": parameter '" + action->params[p].name + "' is in neither part");
    }
    action->operator_params = op_part;
    action->object_params = obj_part;
  }

  Domain domain_;
};

class ProblemReader {
 public:
  ProblemReader(const std::string& file, const Domain& domain) : domain_(domain) { problem_.file = file; }

  Problem read(const SExprDocument& doc) {
    const SExpr& def = read_define(doc, problem_.file, "problem", &problem_.name);
    if (!doc.annotations.empty()) fail(doc.annotations[0].where, "annotations belong in the domain file");
    const SExpr* goal = nullptr;
    const SExpr* init = nullptr;
    for (std::size_t i = 2; i < def.items.size(); ++i) {
      const SExpr& s = expect_list(def.items[i], "a (:section ...)");
      if (s.items.empty() || s.items[0].is_list) fail(s.where, core::expected_got("a (:section ...)", s.describe()));
      const std::string& key = s.items[0].symbol;
      if (key == ":domain") {
        if (s.items.size() != 2) fail(s.where, core::expected_got("(:domain NAME)", s.describe()));
        problem_.domain_name = expect_name(s.items[1], "a domain name");
        if (problem_.domain_name != domain_.name) {
          fail(s.items[1].where, "problem is for domain '" + problem_.domain_name + "' but the domain is '" + domain_.name + "'");
        }
      } else if (key == ":requirements") {
        for (std::size_t r = 1; r < s.items.size(); ++r) {
          if (s.items[r].is_list || supported_requirements().count(s.items[r].symbol) == 0) {
            fail(s.items[r].where, "unsupported requirement " + s.items[r].describe());
          }
        }
      } else if (key == ":objects") {
        for (auto& o : parse_typed_list(s.items, 1, false, "an object name")) {
          if (o.type != "object" && !domain_.type_parent.count(o.type)) fail(o.where, "unknown type '" + o.type + "'");
          if (type_of(o.name)) fail(o.where, "object '" + o.name + "' declared twice (or clashes with a domain constant)");
          problem_.objects.push_back(o);
        }
      } else if (key == ":init") {
        init = &s;
      } else if (key == ":goal") {
        if (s.items.size() != 2) fail(s.where, core::expected_got("(:goal CONDITION)", s.describe()));
        goal = &s.items[1];
      } else {
        fail(s.items[0].where, "unsupported problem section '" + key + "' (expected :domain, :objects, :init or :goal)");
      }
    }
    if (problem_.domain_name.empty()) fail(def.where, "problem has no (:domain NAME)");
    if (!goal) fail(def.where, "problem has no (:goal ...)");
    if (init) {
      for (std::size_t i = 1; i < init->items.size(); ++i) {
        const SExpr& a = init->items[i];
        if (a.is_list && !a.items.empty() && a.items[0].is_symbol("not")) {
          fail(a.where, "negative literals are not allowed in :init (closed world: leave the atom out)");
        }
        AtomExpr atom = read_ground_atom(a);
        if (atom.predicate == "=") fail(a.where, "'=' cannot appear in :init");
        problem_.init.push_back(std::move(atom));
      }
    }
    read_goal(*goal);
    return std::move(problem_);
  }

 private:
  const std::string* type_of(const std::string& name) const {
    for (const auto& c : domain_.constants) {
      if (c.name == name) return &c.type;
    }
    for (const auto& o : problem_.objects) {
      if (o.name == name) return &o.type;
    }
    return nullptr;
  }

  AtomExpr read_ground_atom(const SExpr& e) const {
    if (!e.is_list || e.items.empty() || e.items[0].is_list) {
      fail(e.where, core::expected_got("a ground atom (predicate objects...)", e.describe()));
    }
    AtomExpr atom;
    atom.predicate = e.items[0].symbol;
    atom.where = e.where;
    std::vector<std::string> types;
    for (std::size_t i = 1; i < e.items.size(); ++i) {
      const SExpr& a = e.items[i];
      if (a.is_list) fail(a.where, core::expected_got("an object name", a.describe()));
      if (a.symbol[0] == '?') fail(a.where, "variables are not allowed here: " + a.describe());
      const std::string* type = type_of(a.symbol);
      if (!type) fail(a.where, "unknown object '" + a.symbol + "'");
      types.push_back(*type);
      atom.args.push_back(Term{a.symbol, false, a.where});
    }
    if (atom.predicate == "=") {
      if (atom.args.size() != 2) fail(e.where, "(= a b) needs 2 arguments");
      return atom;
    }
    const PredicateDecl* decl = domain_.find_predicate(atom.predicate);
    if (!decl) fail(e.items[0].where, "unknown predicate '" + atom.predicate + "'");
    if (decl->params.size() != atom.args.size()) {
      fail(e.where, "predicate '" + atom.predicate + "': " +
                        core::expected_got(std::to_string(decl->params.size()) + " arguments",
                                           std::to_string(atom.args.size())));
    }
    for (std::size_t i = 0; i < types.size(); ++i) {
      if (!domain_.is_subtype(types[i], decl->params[i].type)) {
        fail(atom.args[i].where, "predicate '" + atom.predicate + "' argument " + std::to_string(i + 1) + ": " +
                                     core::expected_got("an object of type " + decl->params[i].type,
                                                        "'" + atom.args[i].name + "' of type " + types[i]));
      }
    }
    return atom;
  }

  void read_goal(const SExpr& e) {
    if (!e.is_list) fail(e.where, core::expected_got("a goal condition", e.describe()));
    if (e.items.empty()) return;
    if (e.items[0].is_symbol("and")) {
      for (std::size_t i = 1; i < e.items.size(); ++i) read_goal(e.items[i]);
      return;
    }
    if (e.items[0].is_symbol("not")) {
      if (e.items.size() != 2) fail(e.where, core::expected_got("(not ATOM)", e.describe()));
      problem_.goal.push_back(Literal{false, read_ground_atom(e.items[1])});
      return;
    }
    for (const char* op : {"or", "imply", "exists", "forall"}) {
      if (e.items[0].is_symbol(op)) {
        fail(e.where, std::string("'") + op + "' is not supported in goals (dvr supports conjunctions of literals)");
      }
    }
    problem_.goal.push_back(Literal{true, read_ground_atom(e)});
  }

  const Domain& domain_;
  Problem problem_;
};

}  // namespace

const PredicateDecl* Domain::find_predicate(const std::string& n) const {
  for (const auto& p : predicates) {
    if (p.name == n) return &p;
  }
  return nullptr;
}

const ActionSchema* Domain::find_action(const std::string& n) const {
  for (const auto& a : actions) {
    if (a.name == n) return &a;
  }
  return nullptr;
}

bool Domain::is_subtype(const std::string& type, const std::string& ancestor) const {
  if (ancestor == "object") return true;
  std::string t = type;
  for (std::size_t steps = 0; steps <= type_parent.size(); ++steps) {
    if (t == ancestor) return true;
    if (t == "object") return false;
    auto it = type_parent.find(t);
    if (it == type_parent.end()) return false;
    t = it->second;
  }
  return false;
}

Domain parse_domain(const std::string& text, const std::string& source_name) {
  return DomainReader(source_name).read(parse_sexpr(text, source_name));
}

Problem parse_problem(const std::string& text, const std::string& source_name, const Domain& domain) {
  return ProblemReader(source_name, domain).read(parse_sexpr(text, source_name));
}

Domain load_domain_file(const std::string& path) { return parse_domain(core::read_file(path), path); }

Problem load_problem_file(const std::string& path, const Domain& domain) {
  return parse_problem(core::read_file(path), path, domain);
}

}  // namespace dvr::logic
