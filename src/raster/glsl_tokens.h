// A GLSL token scanner for the loop guard (loop_guard.h): it reads shader text as the
// compiler's preprocessor and parser would split it (GLSL 4.60 sections 3.1-3.6), without
// evaluating anything. Comments are skipped; a preprocessor directive (a line whose first
// character other than white space is '#', continued by backslash-newline, GLSL 4.60
// section 3.3) is one token; everything else is an identifier (keywords included), a
// number or one punctuation character. Positions are byte offsets into the text, so a
// caller can rewrite the text around tokens and keep every other byte (and line) as is.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace plumb {

struct GlslToken {
    enum class Kind { Identifier, Number, Punct, Directive };
    Kind kind;
    size_t begin, end;  // [begin, end) in the text
    int line;           // 0-based physical line of `begin`
};

std::vector<GlslToken> tokenizeGlsl(const std::string &text);

// The token's text.
inline std::string tokenText(const std::string &text, const GlslToken &t) {
    return text.substr(t.begin, t.end - t.begin);
}

// A directive's name and the rest of its text with continuations and comments removed:
// "#  define X(a) a // c" -> name "define", rest "X(a) a".
struct GlslDirective {
    std::string name, rest;
};
GlslDirective parseDirective(const std::string &text, const GlslToken &directive);

}  // namespace plumb
