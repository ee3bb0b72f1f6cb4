#include "raster/glsl_tokens.h"

#include <algorithm>
#include <cctype>

namespace plumb {

namespace {

bool identStart(char c) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool identChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

// Skips a comment starting at text[p] ("//" or "/*"), counting newlines; returns the
// offset after it. A "//" comment ends before its newline.
size_t skipComment(const std::string &text, size_t p, int &line) {
    if (text.compare(p, 2, "//") == 0) {
        while (p < text.size() && text[p] != '\n') ++p;
        return p;
    }
    p += 2;
    while (p < text.size() && text.compare(p, 2, "*/") != 0) {
        if (text[p] == '\n') ++line;
        ++p;
    }
    return std::min(text.size(), p + 2);
}

bool commentAt(const std::string &text, size_t p) {
    return text.compare(p, 2, "//") == 0 || text.compare(p, 2, "/*") == 0;
}

}  // namespace

std::vector<GlslToken> tokenizeGlsl(const std::string &text) {
    std::vector<GlslToken> out;
    size_t p = 0;
    int line = 0;
    bool lineHasToken = false;  // a token other than a comment since the last newline
    const size_t n = text.size();
    while (p < n) {
        const char c = text[p];
        if (c == '\n') {
            ++line;
            lineHasToken = false;
            ++p;
        } else if (c == '\\' && p + 1 < n && text[p + 1] == '\n') {
            ++line;  // a line continuation (GLSL 4.60 section 3.2) outside a directive
            p += 2;
        } else if (c == '\\' && p + 2 < n && text[p + 1] == '\r' && text[p + 2] == '\n') {
            ++line;
            p += 3;
        } else if (std::isspace(static_cast<unsigned char>(c))) {
            ++p;
        } else if (commentAt(text, p)) {
            p = skipComment(text, p, line);
        } else if (c == '#' && !lineHasToken) {
            // A directive runs to the first newline that is neither escaped nor inside a
            // block comment; strings (#include "f", #line 1 "f") are skipped whole so
            // that "//" or "/*" in them start nothing.
            GlslToken t{GlslToken::Kind::Directive, p, p, line};
            while (p < n && text[p] != '\n') {
                if (text[p] == '\\' && p + 1 < n && text[p + 1] == '\n') {
                    ++line;
                    p += 2;
                } else if (text[p] == '\\' && p + 2 < n && text[p + 1] == '\r' &&
                           text[p + 2] == '\n') {
                    ++line;
                    p += 3;
                } else if (commentAt(text, p)) {
                    p = skipComment(text, p, line);
                } else if (text[p] == '"') {
                    ++p;
                    while (p < n && text[p] != '"' && text[p] != '\n') ++p;
                    if (p < n && text[p] == '"') ++p;
                } else {
                    ++p;
                }
            }
            t.end = p;
            out.push_back(t);
        } else if (identStart(c)) {
            GlslToken t{GlslToken::Kind::Identifier, p, p, line};
            while (p < n && identChar(text[p])) ++p;
            t.end = p;
            out.push_back(t);
            lineHasToken = true;
        } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                   (c == '.' && p + 1 < n &&
                    std::isdigit(static_cast<unsigned char>(text[p + 1])))) {
            // A number: digits, '.', suffixes and exponents (with their sign).
            GlslToken t{GlslToken::Kind::Number, p, p, line};
            const bool hex = c == '0' && p + 1 < n && (text[p + 1] == 'x' || text[p + 1] == 'X');
            while (p < n) {
                const char d = text[p];
                if (identChar(d) || d == '.') {
                    ++p;
                } else if ((d == '+' || d == '-') && !hex &&
                           (text[p - 1] == 'e' || text[p - 1] == 'E')) {
                    ++p;
                } else {
                    break;
                }
            }
            t.end = p;
            out.push_back(t);
            lineHasToken = true;
        } else {
            out.push_back({GlslToken::Kind::Punct, p, p + 1, line});
            ++p;
            lineHasToken = true;
        }
    }
    return out;
}

GlslDirective parseDirective(const std::string &text, const GlslToken &d) {
    // The directive's text without continuations and with each comment as one space.
    std::string s;
    int ignored = 0;
    for (size_t p = d.begin; p < d.end;) {
        if (text[p] == '\\' && p + 1 < d.end && (text[p + 1] == '\n' || text[p + 1] == '\r')) {
            p += text[p + 1] == '\r' ? 3 : 2;
        } else if (commentAt(text, p)) {
            p = std::min(d.end, skipComment(text, p, ignored));
            s += ' ';
        } else {
            s += text[p++];
        }
    }
    GlslDirective out;
    size_t p = 1;  // after '#'
    while (p < s.size() && std::isspace(static_cast<unsigned char>(s[p]))) ++p;
    const size_t nameBegin = p;
    while (p < s.size() && identChar(s[p])) ++p;
    out.name = s.substr(nameBegin, p - nameBegin);
    // For "#define F(x)", the '(' right after the name tells a function-like macro: keep
    // the rest exactly from the name's end.
    size_t restBegin = p;
    while (restBegin < s.size() && std::isspace(static_cast<unsigned char>(s[restBegin])))
        ++restBegin;
    size_t restEnd = s.size();
    while (restEnd > restBegin && std::isspace(static_cast<unsigned char>(s[restEnd - 1])))
        --restEnd;
    out.rest = s.substr(restBegin, restEnd - restBegin);
    return out;
}

}  // namespace plumb
