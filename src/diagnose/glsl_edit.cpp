#include "diagnose/glsl_edit.h"

#include <algorithm>
#include <cctype>

#include "raster/glsl_tokens.h"

namespace plumb {

namespace {

std::string trim(const std::string &s) {
    const size_t a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return "";
    const size_t b = s.find_last_not_of(" \t\r\n");
    return s.substr(a, b - a + 1);
}

// A statement on one line: its white space runs (newlines included) as single spaces. (Not
// core/error.h's oneLine, which joins a message's lines with "; ".)
std::string collapseSpace(const std::string &s) {
    std::string out;
    for (char c : trim(s)) {
        const bool space = c == ' ' || c == '\t' || c == '\r' || c == '\n';
        if (space && !out.empty() && out.back() == ' ') continue;
        out += space ? ' ' : c;
    }
    return out;
}

bool isPunct(const std::string &text, const std::vector<GlslToken> &t, size_t i, const char *p) {
    return i < t.size() && t[i].kind == GlslToken::Kind::Punct && tokenText(text, t[i]) == p;
}

// `edited` with the declarations the edit needs after its #version line, for each name the
// original `source` does not name already (the edit's own text names them all).
std::string declare(const std::string &source, const std::string &edited,
                    const std::vector<std::string> &declarations) {
    const std::vector<GlslToken> tokens = tokenizeGlsl(source);
    std::string lines;
    for (const std::string &d : declarations) {
        const std::string name = d.substr(d.rfind(' ') + 1, d.size() - d.rfind(' ') - 2);
        const bool named = std::any_of(tokens.begin(), tokens.end(), [&](const GlslToken &t) {
            return t.kind == GlslToken::Kind::Identifier && tokenText(source, t) == name;
        });
        if (!named && lines.find(d) == std::string::npos) lines += d + "\n";
    }
    if (lines.empty()) return edited;
    for (const GlslToken &t : tokenizeGlsl(edited))
        if (t.kind == GlslToken::Kind::Directive && parseDirective(edited, t).name == "version") {
            const size_t eol = edited.find('\n', t.end - 1);
            if (eol == std::string::npos) return edited + "\n" + lines;
            return edited.substr(0, eol + 1) + lines + edited.substr(eol + 1);
        }
    return lines + edited;
}

}  // namespace

std::vector<AppliedEdit> applyVertexEdit(const std::string &source, const VertexStage::Edit &edit) {
    std::vector<AppliedEdit> out;
    if (edit.target.empty()) return out;
    const std::vector<GlslToken> t = tokenizeGlsl(source);
    for (size_t i = 0; i + 2 < t.size(); ++i) {
        if (t[i].kind != GlslToken::Kind::Identifier || tokenText(source, t[i]) != edit.target)
            continue;
        // A plain `=`: not `==`, and not `+=` and the like (the token before is the target).
        if (!isPunct(source, t, i + 1, "=") || isPunct(source, t, i + 2, "=")) continue;
        // The statement starts at the target, or at the block instance before `.target`.
        size_t start = i;
        if (i >= 2 && isPunct(source, t, i - 1, ".") &&
            t[i - 2].kind == GlslToken::Kind::Identifier)
            start = i - 2;
        else if (i >= 1 && isPunct(source, t, i - 1, "."))
            continue;  // a member of something that is not a plain name
        // The right-hand side: to the `;` outside parentheses.
        size_t end = i + 2;
        int depth = 0;
        for (; end < t.size(); ++end) {
            const std::string p = tokenText(source, t[end]);
            if (t[end].kind != GlslToken::Kind::Punct) continue;
            if (p == "(" || p == "[" || p == "{") ++depth;
            if (p == ")" || p == "]" || p == "}") --depth;
            if (p == ";" && depth == 0) break;
        }
        if (end >= t.size()) continue;
        const size_t rhsBegin = t[i + 1].end, rhsEnd = t[end].begin;
        const std::string rhs = trim(source.substr(rhsBegin, rhsEnd - rhsBegin));
        std::string replacement = edit.replacement;
        for (size_t p = replacement.find('$'); p != std::string::npos;
             p = replacement.find('$', p + rhs.size()))
            replacement.replace(p, 1, rhs);
        AppliedEdit a;
        a.line = t[start].line + 1;
        const size_t lineStart = source.rfind('\n', t[start].begin);
        a.column = int(t[start].begin - (lineStart == std::string::npos ? 0 : lineStart + 1)) + 1;
        const size_t endLineStart = source.rfind('\n', t[end].begin);
        a.endLine = t[end].line + 1;
        a.endColumn =
            int(t[end].end - (endLineStart == std::string::npos ? 0 : endLineStart + 1)) + 1;
        a.text = collapseSpace(source.substr(t[start].begin, t[end].end - t[start].begin));
        const std::string lhs =
            collapseSpace(source.substr(t[start].begin, t[i].end - t[start].begin));
        a.replacement = lhs + " = " + replacement + ";";
        const std::string edited =
            source.substr(0, rhsBegin) + " " + replacement + source.substr(rhsEnd);
        a.editedSource = declare(source, edited, edit.declare);
        out.push_back(a);
    }
    std::reverse(out.begin(), out.end());
    return out;
}

std::vector<CallSite> findCalls(const std::string &source, const std::string &function,
                                const std::vector<std::string> &firstArgs) {
    std::vector<CallSite> out;
    const std::vector<GlslToken> t = tokenizeGlsl(source);
    auto position = [&](size_t offset, int &line, int &column) {
        line = 1 + int(std::count(source.begin(), source.begin() + long(offset), '\n'));
        const size_t lineStart = source.rfind('\n', offset == 0 ? 0 : offset - 1);
        column = int(offset - (lineStart == std::string::npos ? 0 : lineStart + 1)) + 1;
    };
    for (size_t i = 0; i + 1 < t.size(); ++i) {
        if (t[i].kind != GlslToken::Kind::Identifier || tokenText(source, t[i]) != function ||
            !isPunct(source, t, i + 1, "("))
            continue;
        CallSite c;
        c.begin = t[i].begin;
        int depth = 0;
        size_t argBegin = t[i + 1].end;
        size_t j = i + 1;
        for (; j < t.size(); ++j) {
            if (t[j].kind != GlslToken::Kind::Punct) continue;
            const std::string p = tokenText(source, t[j]);
            if (p == "(" || p == "[" || p == "{") ++depth;
            if (p == ")" || p == "]" || p == "}") --depth;
            if ((p == "," && depth == 1) || depth == 0) {
                c.args.push_back({argBegin, t[j].begin});
                argBegin = t[j].end;
            }
            if (depth == 0) break;
        }
        if (j >= t.size()) continue;
        c.end = t[j].end;
        for (auto &[b, e] : c.args) {
            while (b < e && std::isspace(static_cast<unsigned char>(source[b]))) ++b;
            while (e > b && std::isspace(static_cast<unsigned char>(source[e - 1]))) --e;
        }
        if (!firstArgs.empty() &&
            (c.args.empty() ||
             std::find(firstArgs.begin(), firstArgs.end(),
                       source.substr(c.args[0].first, c.args[0].second - c.args[0].first)) ==
                 firstArgs.end()))
            continue;
        position(c.begin, c.line, c.column);
        position(c.end, c.endLine, c.endColumn);
        out.push_back(c);
    }
    return out;
}

AppliedEdit editCalls(const std::string &source, const std::vector<CallSite> &sites, size_t arg,
                      const std::string &rewrite, const std::vector<std::string> &declarations) {
    AppliedEdit a;
    if (sites.empty()) return a;
    auto rewritten = [&](const CallSite &c) {
        const std::string old =
            source.substr(c.args[arg].first, c.args[arg].second - c.args[arg].first);
        std::string r = rewrite;
        for (size_t p = r.find('$'); p != std::string::npos; p = r.find('$', p + old.size()))
            r.replace(p, 1, old);
        return r;
    };
    std::string edited = source;
    for (auto c = sites.rbegin(); c != sites.rend(); ++c) {
        if (arg >= c->args.size()) continue;
        edited.replace(c->args[arg].first, c->args[arg].second - c->args[arg].first, rewritten(*c));
    }
    const CallSite &first = sites.front();
    a.line = first.line;
    a.column = first.column;
    a.endLine = first.endLine;
    a.endColumn = first.endColumn;
    a.text = collapseSpace(source.substr(first.begin, first.end - first.begin));
    if (arg < first.args.size()) {
        std::string call = source.substr(first.begin, first.end - first.begin);
        const size_t b = first.args[arg].first - first.begin,
                     e = first.args[arg].second - first.begin;
        call.replace(b, e - b, rewritten(first));
        a.replacement = collapseSpace(call);
    }
    a.editedSource = declare(source, edited, declarations);
    return a;
}

}  // namespace plumb
