// A small s-expression reader for PDDL: lists, symbols (lower-cased, PDDL is case-insensitive)
// and ';' comments. Comments whose text starts with '@' are kept as annotations (dvr's own
// per-operator declarations, see docs/extending.md, "Writing a PDDL domain for dvr").
// Throws core::InputError with file:line:column on unbalanced parentheses or stray characters.
#pragma once

#include <string>
#include <vector>

#include "core/error.h"

namespace dvr::logic {

struct SExpr {
  bool is_list = false;
  std::string symbol;          // lower-cased; empty for lists
  std::vector<SExpr> items;    // children of a list
  core::InputLocation where;   // file, line and column of the symbol or the '('

  bool is_symbol() const { return !is_list; }
  bool is_symbol(const char* text) const { return !is_list && symbol == text; }
  // "(" ... ")" or the symbol itself, shortened, for error messages.
  std::string describe() const;
};

struct Annotation {
  std::string text;  // the comment after ';' characters and blanks, starting with '@'
  core::InputLocation where;
};

struct SExprDocument {
  std::vector<SExpr> top;               // top-level expressions in file order
  std::vector<Annotation> annotations;  // '@' comments in file order
};

// Parses `text`; `source_name` is used as the file name in errors and locations.
SExprDocument parse_sexpr(const std::string& text, const std::string& source_name);

}  // namespace dvr::logic
