#include "logic/sexpr.h"

#include <cctype>

namespace dvr::logic {
namespace {

class Reader {
 public:
  Reader(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  SExprDocument read() {
    SExprDocument doc;
    std::vector<SExpr> stack;  // open lists
    for (;;) {
      skip_blanks_and_comments(doc);
      if (pos_ >= text_.size()) break;
      char c = text_[pos_];
      if (c == '(') {
        SExpr list;
        list.is_list = true;
        list.where = here();
        stack.push_back(std::move(list));
        advance();
      } else if (c == ')') {
        if (stack.empty()) throw core::InputError(here(), "unbalanced ')': no list is open");
        advance();
        SExpr done = std::move(stack.back());
        stack.pop_back();
        if (stack.empty()) {
          doc.top.push_back(std::move(done));
        } else {
          stack.back().items.push_back(std::move(done));
        }
      } else {
        SExpr sym = read_symbol();
        if (stack.empty()) {
          doc.top.push_back(std::move(sym));
        } else {
          stack.back().items.push_back(std::move(sym));
        }
      }
    }
    if (!stack.empty()) {
      throw core::InputError(stack.back().where,
                             "unbalanced '(': the list opened here is never closed");
    }
    return doc;
  }

 private:
  core::InputLocation here() const { return core::InputLocation{file_, line_, column_, ""}; }

  void advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    ++pos_;
  }

  void skip_blanks_and_comments(SExprDocument& doc) {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (std::isspace(static_cast<unsigned char>(c))) {
        advance();
      } else if (c == ';') {
        core::InputLocation where = here();
        std::string comment;
        while (pos_ < text_.size() && text_[pos_] != '\n') {
          comment += text_[pos_];
          advance();
        }
        std::size_t start = comment.find_first_not_of("; \t");
        if (start != std::string::npos && comment[start] == '@') {
          std::size_t end = comment.find_last_not_of(" \t\r");
          where.column += static_cast<int>(start);
          doc.annotations.push_back(Annotation{comment.substr(start, end - start + 1), where});
        }
      } else {
        break;
      }
    }
  }

  static bool is_symbol_char(char c) {
    unsigned char u = static_cast<unsigned char>(c);
    return std::isalnum(u) || c == '-' || c == '_' || c == '?' || c == ':' || c == '=' ||
           c == '.' || c == '+' || c == '*' || c == '/' || c == '<' || c == '>';
  }

  SExpr read_symbol() {
    SExpr sym;
    sym.where = here();
    while (pos_ < text_.size() && is_symbol_char(text_[pos_])) {
      sym.symbol += static_cast<char>(std::tolower(static_cast<unsigned char>(text_[pos_])));
      advance();
    }
    if (sym.symbol.empty()) {
      std::string shown(1, text_[pos_]);
      throw core::InputError(sym.where, "unexpected character '" + shown + "' in PDDL");
    }
    return sym;
  }

  const std::string& text_;
  const std::string& file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
};

}  // namespace

std::string SExpr::describe() const {
  if (!is_list) return "'" + symbol + "'";
  std::string out = "(";
  for (std::size_t i = 0; i < items.size() && out.size() < 40; ++i) {
    if (i > 0) out += ' ';
    out += items[i].is_list ? std::string("(...)") : items[i].symbol;
  }
  return out + ")";
}

SExprDocument parse_sexpr(const std::string& text, const std::string& source_name) {
  return Reader(text, source_name).read();
}

}  // namespace dvr::logic
