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

// An edit's location and text: the call `c` of `source`.
void locateAt(AppliedEdit &a, const std::string &source, const CallSite &c) {
    a.line = c.line;
    a.column = c.column;
    a.endLine = c.endLine;
    a.endColumn = c.endColumn;
    a.text = collapseSpace(source.substr(c.begin, c.end - c.begin));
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
    locateAt(a, source, first);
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

std::string argumentText(const std::string &source, const CallSite &c, size_t k) {
    if (k >= c.args.size()) return "";
    return source.substr(c.args[k].first, c.args[k].second - c.args[k].first);
}

AppliedEdit replaceCalls(const std::string &source, const std::vector<CallSite> &sites,
                         const std::string &rewrite) {
    AppliedEdit a;
    if (sites.empty()) return a;
    auto rewritten = [&](const CallSite &c) {
        std::string r;
        for (size_t p = 0; p < rewrite.size(); ++p) {
            if (rewrite[p] != '$') {
                r += rewrite[p];
                continue;
            }
            if (p + 1 < rewrite.size() && std::isdigit(static_cast<unsigned char>(rewrite[p + 1])))
                r += argumentText(source, c, size_t(rewrite[++p] - '0'));
            else
                r += source.substr(c.begin, c.end - c.begin);
        }
        return r;
    };
    std::vector<CallSite> ordered = sites;
    std::sort(ordered.begin(), ordered.end(),
              [](const CallSite &x, const CallSite &y) { return x.begin < y.begin; });
    std::string edited = source;
    for (auto c = ordered.rbegin(); c != ordered.rend(); ++c)
        edited.replace(c->begin, c->end - c->begin, rewritten(*c));
    const CallSite &first = ordered.front();
    locateAt(a, source, first);
    a.replacement = collapseSpace(rewritten(first));
    a.editedSource = edited;
    return a;
}

namespace {

// A recursive-descent reading of constantValue's grammar over the tokens [i, end).
struct ConstantReader {
    const std::string &text;
    const std::vector<GlslToken> &t;
    size_t i = 0;

    bool punct(const char *p) {
        if (isPunct(text, t, i, p)) return ++i, true;
        return false;
    }
    // One level of precedence: operands read by `next`, joined by `op` and `inverse` (+ and
    // -, * and /); a division by zero is no value.
    template <class Next>
    std::optional<double> level(Next next, const char *op, const char *inverse) {
        std::optional<double> v = (this->*next)();
        while (v) {
            const bool forward = punct(op);
            if (!forward && !punct(inverse)) break;
            const std::optional<double> r = (this->*next)();
            if (!r || (!forward && *op == '*' && *r == 0)) return std::nullopt;
            v = *op == '+' ? (forward ? *v + *r : *v - *r) : (forward ? *v * *r : *v / *r);
        }
        return v;
    }
    std::optional<double> sum() { return level(&ConstantReader::product, "+", "-"); }
    std::optional<double> product() { return level(&ConstantReader::unary, "*", "/"); }
    std::optional<double> unary() {
        if (punct("-")) {
            const auto v = unary();
            return v ? std::optional<double>(-*v) : std::nullopt;
        }
        if (punct("+")) return unary();
        return primary();
    }
    std::optional<double> primary() {
        if (i >= t.size()) return std::nullopt;
        const GlslToken &k = t[i];
        if (k.kind == GlslToken::Kind::Number) {
            ++i;
            std::string n = tokenText(text, k);
            if (!n.empty() && (n.back() == 'f' || n.back() == 'F')) n.pop_back();
            try {
                size_t used = 0;
                const double v = std::stod(n, &used);
                return used == n.size() ? std::optional<double>(v) : std::nullopt;
            } catch (const std::exception &) {
                return std::nullopt;
            }
        }
        if (punct("(")) {
            const auto v = sum();
            return v && punct(")") ? v : std::nullopt;
        }
        if (k.kind == GlslToken::Kind::Identifier) {
            const std::string name = tokenText(text, k);
            if (name != "float" && name != "vec2" && name != "vec3" && name != "vec4")
                return std::nullopt;
            ++i;
            if (!punct("(")) return std::nullopt;
            std::optional<double> v = sum();
            while (v && punct(",")) {
                const auto next = sum();
                if (!next || *next != *v) return std::nullopt;
            }
            return v && punct(")") ? v : std::nullopt;
        }
        return std::nullopt;
    }
};

}  // namespace

AppliedEdit editBindings(const std::string &text,
                         const std::map<std::string, std::string> &values) {
    AppliedEdit a;
    // Each entry's value span, found as the key's string, a colon, the value's string.
    struct Span {
        size_t keyBegin, valueBegin, valueEnd;  // the value without its quotes
    };
    std::vector<std::pair<Span, std::string>> spans;
    for (const auto &[key, value] : values) {
        const std::string quoted = "\"" + key + "\"";
        size_t k = text.find(quoted);
        if (k == std::string::npos) return AppliedEdit{};
        size_t p = text.find_first_not_of(" \t\r\n", k + quoted.size());
        if (p == std::string::npos || text[p] != ':') return AppliedEdit{};
        p = text.find_first_not_of(" \t\r\n", p + 1);
        if (p == std::string::npos || text[p] != '"') return AppliedEdit{};
        const size_t end = text.find('"', p + 1);
        if (end == std::string::npos) return AppliedEdit{};
        spans.push_back({{k, p + 1, end}, value});
    }
    if (spans.empty()) return a;
    std::sort(spans.begin(), spans.end(),
              [](const auto &x, const auto &y) { return x.first.keyBegin < y.first.keyBegin; });
    std::string edited = text;
    for (auto s = spans.rbegin(); s != spans.rend(); ++s)
        edited.replace(s->first.valueBegin, s->first.valueEnd - s->first.valueBegin, s->second);
    const Span &first = spans.front().first;
    const size_t lineStart = text.rfind('\n', first.keyBegin);
    a.line = 1 + int(std::count(text.begin(), text.begin() + long(first.keyBegin), '\n'));
    a.column = int(first.keyBegin - (lineStart == std::string::npos ? 0 : lineStart + 1)) + 1;
    a.endLine = a.line;
    a.endColumn = a.column + int(first.valueEnd + 1 - first.keyBegin);
    a.text = text.substr(first.keyBegin, first.valueEnd + 1 - first.keyBegin);
    auto entry = [&](const std::pair<Span, std::string> &s) {
        return text.substr(s.first.keyBegin, s.first.valueBegin - s.first.keyBegin) + s.second +
               "\"";
    };
    a.replacement = entry(spans.front());
    for (size_t i = 1; i < spans.size(); ++i)
        a.together += std::string(a.together.empty() ? "" : ", ") + "`" + entry(spans[i]) + "`";
    a.editedSource = edited;
    return a;
}

std::optional<TextureRole> roleNamedBy(const std::string &samplerName) {
    // The name's words, lower case: split at '_', digits and lower-to-upper steps.
    std::vector<std::string> words(1);
    for (size_t i = 0; i < samplerName.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(samplerName[i]);
        // "uAlbedo" -> u, albedo; "uAOTex" -> u, ao, tex (an acronym ends before a word).
        const auto at = [&](size_t j) { return static_cast<unsigned char>(samplerName[j]); };
        const bool step =
            i > 0 && std::isupper(c) &&
            (std::islower(at(i - 1)) ||
             (std::isupper(at(i - 1)) && i + 1 < samplerName.size() && std::islower(at(i + 1))));
        if (!std::isalpha(c) || step) words.emplace_back();
        if (std::isalpha(c)) words.back() += char(std::tolower(c));
    }
    // Words a course or an engine uses for each role (English and French); a word counts
    // when it starts with one of them ("normale", "albedomap").
    static const std::vector<std::pair<TextureRole, std::vector<std::string>>> kWords = {
        {TextureRole::BaseColor, {"albedo", "color", "colour", "couleur", "diffuse", "base"}},
        {TextureRole::MetallicRoughness, {"metal", "rough", "orm", "arm", "mr"}},
        {TextureRole::Normal, {"normal", "bump", "nrm"}},
        {TextureRole::Occlusion, {"ao", "occlusion"}},
        {TextureRole::Emissive, {"emissi", "emission", "glow"}},
    };
    std::optional<TextureRole> found;
    for (const auto &[role, list] : kWords)
        for (const std::string &w : words)
            for (const std::string &prefix : list)
                if (w.rfind(prefix, 0) == 0 && (prefix.size() > 2 || w == prefix)) {
                    if (found && *found != role) return std::nullopt;
                    found = role;
                }
    return found;
}

std::optional<double> constantValue(const std::string &expression) {
    const std::vector<GlslToken> t = tokenizeGlsl(expression);
    ConstantReader r{expression, t};
    const std::optional<double> v = r.sum();
    return v && r.i == t.size() ? v : std::nullopt;
}

}  // namespace plumb
