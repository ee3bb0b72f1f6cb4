#include "raster/loop_guard.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <set>

#include "core/error.h"
#include "raster/glsl_tokens.h"

namespace plumb {

namespace {

using Kind = GlslToken::Kind;

// ---- Where a physical line is in the user's files (#line L S, GLSL 4.60 section 3.4) ----

struct LineMap {
    struct Mark {
        int physical;  // the directive's (last) physical line
        int line;
        int string;  // -1: `#line L` alone keeps the source string
    };
    std::vector<Mark> marks;  // in text order
    // The logical (line, source string) of physical line p (0-based).
    std::pair<int, int> at(int p) const {
        int line = p + 1, string = 0;
        for (const Mark &m : marks) {
            if (m.physical >= p) break;
            line = m.line + (p - m.physical - 1);
            if (m.string >= 0) string = m.string;
        }
        return {line, string};
    }
};

LineMap lineMap(const std::string &text, const std::vector<GlslToken> &tokens) {
    LineMap map;
    for (const GlslToken &t : tokens) {
        if (t.kind != Kind::Directive) continue;
        const GlslDirective d = parseDirective(text, t);
        if (d.name != "line") continue;
        char *end = nullptr, *end2 = nullptr;
        const long line = std::strtol(d.rest.c_str(), &end, 10);
        long string = std::strtol(end, &end2, 10);
        if (end2 == end) string = -1;
        // The line after the directive's last physical line is `line`.
        int last = t.line;
        for (size_t p = t.begin; p < t.end; ++p) last += text[p] == '\n';
        map.marks.push_back({last, int(line), int(string)});
    }
    return map;
}

struct Failure {
    size_t offset;
    std::string why;
};

int lineOf(const std::string &text, size_t offset) {
    return int(std::count(text.begin(), text.begin() + long(std::min(offset, text.size())), '\n'));
}

[[noreturn]] void fail(const std::string &text, const std::vector<GlslToken> &tokens,
                       const std::vector<std::string> &files, const Failure &f) {
    const auto [line, string] = lineMap(text, tokens).at(lineOf(text, f.offset));
    const std::string file =
        string >= 0 && size_t(string) < files.size() ? files[size_t(string)] : "";
    throw LoopGuardError(file, line, f.why);
}

// ---- Edits: insertions and replacements at byte offsets -------------------------------
// None adds a line, but for the declarations before a conditional block (followed by a
// #line that restores the numbering).

struct Edit {
    size_t begin, end;  // replaced span ([begin, begin) for an insertion)
    std::string text;
};

std::string applyEdits(const std::string &text, std::vector<Edit> edits) {
    std::stable_sort(edits.begin(), edits.end(),
                     [](const Edit &a, const Edit &b) { return a.begin < b.begin; });
    std::string out;
    size_t p = 0;
    for (const Edit &e : edits) {
        out.append(text, p, e.begin - p);
        out += e.text;
        p = std::max(p, e.end);
    }
    out.append(text, p, std::string::npos);
    return out;
}

// ---- Macros that hold statements, expanded in place ------------------------------------

const std::set<std::string> &statementWords() {
    static const std::set<std::string> words = {"for",    "while",   "do",  "break", "continue",
                                                "return", "discard", "if",  "else",  "switch",
                                                "case",   "default", "main"};
    return words;
}

// A token of a macro body or argument: its text, and whether it touched the token before
// it in its source (tokens are rejoined with a space unless they did: a space between two
// that did not touch changes nothing, none between `+` `+` would make `++`).
struct MacroToken {
    std::string s;
    bool glued = false;
    bool operator==(const std::string &o) const { return s == o; }
    bool operator!=(const std::string &o) const { return s != o; }
};

struct Macro {
    bool functionLike = false;
    std::vector<std::string> params;
    std::vector<MacroToken> body;
    bool hashOps = false;      // # or ## (not followed here)
    bool conditional = false;  // a definition or #undef inside #if: not known here
};

// The tokens of a piece of GLSL (a macro body or parameter list).
std::vector<MacroToken> macroTokens(const std::string &s) {
    std::vector<MacroToken> out;
    size_t previousEnd = std::string::npos;
    // A leading '#' would be read as a directive; bodies with '#' are refused anyway.
    for (const GlslToken &t : tokenizeGlsl(s)) {
        if (t.kind == Kind::Directive) continue;
        out.push_back({tokenText(s, t), t.begin == previousEnd});
        previousEnd = t.end;
    }
    return out;
}

std::string joinTokens(const std::vector<MacroToken> &tokens) {
    std::string out;
    for (const MacroToken &t : tokens) out += (out.empty() || t.glued ? "" : " ") + t.s;
    return out;
}

class MacroExpander {
  public:
    explicit MacroExpander(const std::string &text) : text_(text) {}

    // Returns the text with every use of a structural macro replaced by its expansion
    // (plus the newlines the use spanned); `changed` says whether there was any.
    std::string run(bool &changed) {
        const std::vector<GlslToken> tokens = tokenizeGlsl(text_);
        std::vector<Edit> edits;
        int depth = 0;  // of #if
        for (size_t i = 0; i < tokens.size(); ++i) {
            const GlslToken &t = tokens[i];
            if (t.kind == Kind::Directive) {
                directive(t, depth);
                continue;
            }
            if (t.kind != Kind::Identifier) continue;
            const std::string name = tokenText(text_, t);
            auto it = macros_.find(name);
            if (it == macros_.end() || !structural(name)) continue;
            if (it->second.conditional)
                throw Failure{t.begin, "the macro " + name +
                                           " holds statements and is defined inside "
                                           "#if/#ifdef, so plumb cannot tell which "
                                           "definition the compiler uses"};
            if (it->second.hashOps)
                throw Failure{t.begin, "the macro " + name + " holds statements and uses # or ##"};
            // The use: the name, and for a function-like macro its parenthesised
            // arguments (which may span lines).
            std::vector<MacroToken> use = {{name, false}};
            size_t last = i;
            if (it->second.functionLike) {
                if (i + 1 >= tokens.size() || tokenText(text_, tokens[i + 1]) != "(")
                    continue;  // the name alone is not a use (C99 6.10.3)
                int parens = 0;
                for (last = i + 1; last < tokens.size(); ++last) {
                    if (tokens[last].kind == Kind::Directive)
                        throw Failure{t.begin,
                                      "a preprocessor directive inside the "
                                      "arguments of the macro " +
                                          name};
                    const std::string s = tokenText(text_, tokens[last]);
                    use.push_back({s, tokens[last].begin == tokens[last - 1].end});
                    parens += s == "(" ? 1 : s == ")" ? -1 : 0;
                    if (parens == 0) break;
                }
                if (last >= tokens.size())
                    throw Failure{t.begin, "the arguments of the macro " + name + " do not end"};
            }
            std::set<std::string> disabled;
            const std::vector<MacroToken> expanded = expand(use, disabled, t.begin);
            for (const MacroToken &e : expanded)
                if (macros_.count(e.s) && structural(e.s))
                    throw Failure{t.begin, "the macro " + name +
                                               " expands to a use of a macro that holds "
                                               "statements (" +
                                               e.s +
                                               ") that plumb "
                                               "cannot expand"};
            // Spaces either side: the expansion never glues onto its neighbours.
            std::string replacement = " " + joinTokens(expanded) + " ";
            const size_t begin = t.begin, end = tokens[last].end;
            replacement += std::string(
                size_t(std::count(text_.begin() + long(begin), text_.begin() + long(end), '\n')),
                '\n');
            edits.push_back({begin, end, replacement});
            i = last;
        }
        changed = !edits.empty();
        return applyEdits(text_, edits);
    }

  private:
    void directive(const GlslToken &t, int &depth) {
        const GlslDirective d = parseDirective(text_, t);
        if (d.name == "if" || d.name == "ifdef" || d.name == "ifndef") ++depth;
        if (d.name == "endif") depth = std::max(0, depth - 1);
        if (d.name != "define" && d.name != "undef") return;
        size_t p = 0;
        while (p < d.rest.size() &&
               (std::isalnum(static_cast<unsigned char>(d.rest[p])) || d.rest[p] == '_'))
            ++p;
        const std::string name = d.rest.substr(0, p);
        if (name.empty()) return;
        const bool wasConditional = macros_.count(name) && macros_[name].conditional;
        if (d.name == "undef") {
            if (depth > 0 || wasConditional) {
                macros_[name].conditional = true;
            } else {
                macros_.erase(name);
            }
            return;
        }
        Macro m;
        std::string body = d.rest.substr(p);
        if (!body.empty() && body[0] == '(') {  // no space: function-like
            m.functionLike = true;
            const size_t close = body.find(')');
            if (close == std::string::npos) return;  // the compiler reports it
            for (const MacroToken &t : macroTokens(body.substr(1, close - 1)))
                if (t.s != ",") m.params.push_back(t.s);
            body = body.substr(close + 1);
        }
        m.hashOps = body.find('#') != std::string::npos;
        m.body = macroTokens(body);
        // A macro whose definition depends on #if is unknown here, whichever came first.
        m.conditional = depth > 0 || wasConditional;
        if (m.conditional && macros_.count(name)) {
            // Keep the older definition's text: structural() then asks about both.
            Macro &old = macros_[name];
            old.conditional = true;
            old.body.insert(old.body.end(), m.body.begin(), m.body.end());
            old.hashOps |= m.hashOps;
            return;
        }
        macros_[name] = m;
    }

    // Whether the macro's expansion holds statements: a statement keyword, a brace or a
    // semicolon, unbalanced parentheses, or a macro that does.
    bool structural(const std::string &name) {
        std::set<std::string> seen;
        return structural(name, seen);
    }
    bool structural(const std::string &name, std::set<std::string> &seen) {
        if (!seen.insert(name).second) return false;
        auto it = macros_.find(name);
        if (it == macros_.end()) return false;
        int parens = 0;
        for (const MacroToken &t : it->second.body) {
            const std::string &s = t.s;
            if (statementWords().count(s) || s == "{" || s == "}" || s == ";") return true;
            parens += s == "(" ? 1 : s == ")" ? -1 : 0;
            if (macros_.count(s) && structural(s, seen)) return true;
        }
        return parens != 0;
    }

    // Expands the structural macros in `in` (C99 6.10.3.4: a macro is not re-expanded
    // inside its own expansion).
    std::vector<MacroToken> expand(const std::vector<MacroToken> &in,
                                   std::set<std::string> &disabled, size_t at) {
        std::vector<MacroToken> out;
        for (size_t i = 0; i < in.size(); ++i) {
            auto it = macros_.find(in[i].s);
            if (it == macros_.end() || disabled.count(in[i].s) || !structural(in[i].s) ||
                it->second.conditional || it->second.hashOps) {
                out.push_back(in[i]);
                continue;
            }
            const Macro m = it->second;
            const bool glued = in[i].glued;
            std::vector<std::vector<MacroToken>> args;
            if (m.functionLike) {
                if (i + 1 >= in.size() || in[i + 1] != "(") {
                    out.push_back(in[i]);
                    continue;
                }
                int parens = 0;
                args.emplace_back();
                size_t j = i + 1;
                for (; j < in.size(); ++j) {
                    const std::string &s = in[j].s;
                    if (s == "(" && parens++ == 0) continue;
                    if (s == ")" && --parens == 0) break;
                    if (s == "," && parens == 1) {
                        args.emplace_back();
                        continue;
                    }
                    args.back().push_back(in[j]);
                }
                if (j >= in.size())
                    throw Failure{at, "the arguments of the macro " + in[i].s + " do not end"};
                if (m.params.empty() && args.size() == 1 && args[0].empty()) args.clear();
                if (args.size() != m.params.size())
                    throw Failure{at, "the macro " + in[i].s + " takes " +
                                          std::to_string(m.params.size()) + " arguments"};
                i = j;
            }
            // Each argument, and what follows it, keeps a space on either side.
            std::vector<MacroToken> substituted;
            bool afterArgument = false;
            for (const MacroToken &t : m.body) {
                auto p = std::find(m.params.begin(), m.params.end(), t.s);
                if (p == m.params.end()) {
                    substituted.push_back({t.s, t.glued && !afterArgument});
                    afterArgument = false;
                } else {
                    std::vector<MacroToken> a =
                        expand(args[size_t(p - m.params.begin())], disabled, at);
                    if (!a.empty()) a[0].glued = false;
                    substituted.insert(substituted.end(), a.begin(), a.end());
                    afterArgument = true;
                }
            }
            if (!substituted.empty()) substituted[0].glued = glued;
            const std::string self = it->first;
            disabled.insert(self);
            const std::vector<MacroToken> again = expand(substituted, disabled, at);
            disabled.erase(self);
            out.insert(out.end(), again.begin(), again.end());
            // The expansion never glues onto what follows it.
            if (i + 1 < in.size()) {
                std::vector<MacroToken> rest(in.begin() + long(i) + 1, in.end());
                rest[0].glued = false;
                const std::vector<MacroToken> tail = expand(rest, disabled, at);
                out.insert(out.end(), tail.begin(), tail.end());
                return out;
            }
        }
        return out;
    }

    const std::string &text_;
    std::map<std::string, Macro> macros_;
};

// ---- The statement parser ------------------------------------------------------------

class Parser {
  public:
    Parser(const std::string &text, const std::vector<GlslToken> &tokens)
        : text_(text), all_(tokens) {
        for (size_t i = 0; i < tokens.size(); ++i) {
            if (tokens[i].kind == Kind::Directive)
                directives_.push_back({i, code_.size()});
            else
                code_.push_back(i);
        }
    }

    void parse() {
        while (i_ < code_.size()) {
            boundaries_.insert(i_);
            externalDeclaration();
        }
        boundaries_.insert(i_);
        checkConditionals();
    }

    int loops() const { return loops_; }
    const std::vector<Edit> &edits() const { return edits_; }
    // The code token where the guard's declarations go: the first function definition.
    size_t firstFunction() const { return firstFunction_; }
    const GlslToken &codeToken(size_t i) const { return all_[code_[i]]; }
    // The #if directive (token index) that encloses code token `c` outermost, or npos.
    size_t outermostConditional(size_t c) const {
        std::vector<size_t> open;
        for (const auto &[token, nextCode] : directives_) {
            if (nextCode > c) break;
            const std::string name = parseDirective(text_, all_[token]).name;
            if (name == "if" || name == "ifdef" || name == "ifndef") open.push_back(token);
            if (name == "endif" && !open.empty()) open.pop_back();
        }
        return open.empty() ? std::string::npos : open.front();
    }

  private:
    // ---- Tokens
    bool eof(size_t i) const { return i >= code_.size(); }
    std::string text(size_t i) const {
        return eof(i) ? std::string() : tokenText(text_, codeToken(i));
    }
    bool is(size_t i, const char *s) const { return text(i) == s; }
    size_t offset(size_t i) const { return eof(i) ? text_.size() : codeToken(i).begin; }
    [[noreturn]] void failAt(size_t i, const std::string &why) const {
        throw Failure{offset(i), why};
    }
    void expect(const char *s) {
        if (!is(i_, s)) failAt(i_, std::string("expected '") + s + "' here");
        ++i_;
    }
    // Skips from i_ (at an opening '(') to after its ')'.
    void parenGroup() {
        if (!is(i_, "(")) failAt(i_, "expected '(' here");
        int depth = 0;
        for (; !eof(i_); ++i_) {
            depth += is(i_, "(") ? 1 : is(i_, ")") ? -1 : 0;
            if (depth == 0) {
                ++i_;
                return;
            }
        }
        failAt(i_, "unbalanced parentheses");
    }
    // The first code token at or after `from`, at bracket depth 0, whose text is one of
    // `stops`; fails on a statement keyword or a brace that no initializer list explains.
    size_t scanTo(size_t from, const std::set<std::string> &stops, bool allowBraces) const {
        int depth = 0;
        for (size_t i = from; !eof(i); ++i) {
            const std::string s = text(i);
            if (depth == 0 && stops.count(s)) return i;
            if (s == "(" || s == "[") ++depth;
            if (s == ")" || s == "]") --depth;
            if (depth < 0) failAt(i, "unbalanced parentheses");
            if (codeToken(i).kind == Kind::Identifier && statementWords().count(s) && s != "main")
                failAt(i, "'" + s + "' where plumb expects an expression (a macro?)");
            if (s == "{") {
                // Initializer lists (GLSL 4.60 section 4.1.11) and struct bodies.
                const std::string before = i > from ? text(i - 1) : std::string();
                const bool list = before == "=" || before == "," || before == "{";
                const bool structBody =
                    before == "struct" || (i >= from + 2 && text(i - 2) == "struct");
                if (!allowBraces && !list && !structBody)
                    failAt(i, "a '{' that opens no block plumb knows (a macro?)");
                i = skipBraces(i);
            } else if (s == "}") {
                failAt(i, "an unexpected '}'");
            }
        }
        failAt(from, "this statement does not end");
    }
    size_t skipBraces(size_t i) const {
        int depth = 0;
        for (; !eof(i); ++i) {
            depth += is(i, "{") ? 1 : is(i, "}") ? -1 : 0;
            if (depth == 0) return i;
        }
        failAt(i, "unbalanced braces");
    }
    void insert(size_t at, const std::string &s) { edits_.push_back({at, at, s}); }

    // ---- Declarations and functions
    void externalDeclaration() {
        const size_t start = i_;
        int depth = 0;
        for (; !eof(i_); ++i_) {
            const std::string s = text(i_);
            if (s == "(") ++depth;
            if (s == ")") --depth;
            if (depth != 0) continue;
            if (s == ";") {
                ++i_;
                return;
            }
            if (codeToken(i_).kind == Kind::Identifier && statementWords().count(s) && s != "main")
                failAt(i_, "'" + s + "' outside a function");
            if (s == "}") failAt(i_, "an unexpected '}'");
            if (s != "{") continue;
            if (i_ > start && is(i_ - 1, ")")) {  // a function definition
                if (firstFunction_ == std::string::npos) firstFunction_ = start;
                functionBody();
                return;
            }
            i_ = skipBraces(i_);  // a struct or an interface block: on to its ';'
        }
        failAt(start, "this declaration does not end");
    }

    void functionBody() {
        loopStack_.clear();
        breakables_.clear();
        expect("{");
        statementList();
    }

    // Statements up to and past the closing '}'.
    void statementList() {
        while (!is(i_, "}")) {
            if (eof(i_)) failAt(i_, "a block does not end");
            boundaries_.insert(i_);
            statement();
        }
        boundaries_.insert(i_);
        ++i_;
    }

    void statement() {
        const std::string s = text(i_);
        if (s == "{") {
            ++i_;
            statementList();
        } else if (s == "if") {
            ++i_;
            parenGroup();
            statement();
            if (is(i_, "else")) {
                ++i_;
                statement();
            }
        } else if (s == "for") {
            forLoop();
        } else if (s == "while") {
            ++i_;
            const int k = loops_++;
            const size_t open = i_;
            parenGroup();
            guardCondition(k, open + 1, i_ - 1);
            loopBody(k);
        } else if (s == "do") {
            ++i_;
            const int k = loops_++;
            loopBody(k);
            expect("while");
            const size_t open = i_;
            parenGroup();
            guardCondition(k, open + 1, i_ - 1);
            expect(";");
        } else if (s == "switch") {
            ++i_;
            parenGroup();
            expect("{");
            breakables_.push_back(-1);  // a switch: its break is its own
            statementList();
            breakables_.pop_back();
        } else if (s == "case") {
            i_ = scanTo(i_ + 1, {":"}, false) + 1;
        } else if (s == "default") {
            ++i_;
            expect(":");
        } else if (s == "break") {
            const size_t at = i_++;
            expect(";");
            if (!breakables_.empty() && breakables_.back() >= 0) {
                insert(offset(at),
                       "{ plumb_loopN[" + std::to_string(breakables_.back()) + "] = 0; ");
                insert(codeToken(i_ - 1).end, " }");
            }
        } else if (s == "return") {
            const size_t at = i_;
            i_ = scanTo(i_ + 1, {";"}, false) + 1;
            if (!loopStack_.empty()) {
                std::string reset = "{ ";
                for (int k : loopStack_) reset += "plumb_loopN[" + std::to_string(k) + "] = 0; ";
                insert(offset(at), reset);
                insert(codeToken(i_ - 1).end, " }");
            }
        } else if (s == "continue" || s == "discard") {
            ++i_;
            expect(";");
        } else if (s == ";") {
            ++i_;
        } else if (s == "else") {
            failAt(i_, "an 'else' without its 'if'");
        } else {
            i_ = scanTo(i_, {";"}, false) + 1;
        }
    }

    void forLoop() {
        ++i_;
        expect("(");
        const size_t init = i_;
        i_ = scanTo(init, {";"}, false) + 1;
        const size_t cond = i_;
        const size_t condEnd = scanTo(cond, {";"}, false);
        const size_t step = condEnd + 1;
        const size_t close = scanTo(step, {")"}, false);
        const int k = loops_++;
        if (cond == condEnd)  // for (init; ; step): the condition is true
            insert(offset(condEnd), "plumb_loopGuard(" + std::to_string(k) + ", true)");
        else
            guardCondition(k, cond, condEnd);
        i_ = close + 1;
        loopBody(k);
    }

    // Wraps the condition tokens [begin, end).
    void guardCondition(int k, size_t begin, size_t end) {
        if (begin >= end) failAt(begin, "a loop without a condition");
        // `while (bool b = f())` (GLSL 4.60 section 6.3): the guard cannot wrap it.
        if (end - begin >= 3 && codeToken(begin).kind == Kind::Identifier &&
            codeToken(begin + 1).kind == Kind::Identifier && is(begin + 2, "="))
            failAt(begin, "a declaration as a loop condition");
        insert(offset(begin), "plumb_loopGuard(" + std::to_string(k) + ", (");
        insert(codeToken(end - 1).end, "))");
    }

    void loopBody(int k) {
        loopStack_.push_back(k);
        breakables_.push_back(k);
        statement();
        breakables_.pop_back();
        loopStack_.pop_back();
    }

    // Preprocessor conditionals must sit between statements of one block (or between
    // declarations), where every branch is whole statements: elsewhere the guard could
    // tie a break to the loop of the wrong branch.
    void checkConditionals() const {
        for (const auto &[token, nextCode] : directives_) {
            const std::string name = parseDirective(text_, all_[token]).name;
            if (name != "if" && name != "ifdef" && name != "ifndef" && name != "elif" &&
                name != "else" && name != "endif")
                continue;
            if (!boundaries_.count(nextCode))
                throw Failure{all_[token].begin, "#" + name +
                                                     " inside a statement (each branch of a "
                                                     "conditional must hold whole statements)"};
        }
    }

    const std::string &text_;
    const std::vector<GlslToken> &all_;
    std::vector<size_t> code_;                           // indices into all_
    std::vector<std::pair<size_t, size_t>> directives_;  // (token, next code index)
    size_t i_ = 0;
    int loops_ = 0;
    std::vector<Edit> edits_;
    std::set<size_t> boundaries_;
    std::vector<int> loopStack_;   // loops around the statement, in this function
    std::vector<int> breakables_;  // loop index, or -1 for a switch
    size_t firstFunction_ = std::string::npos;
};

// The guard's declarations, on one line.
std::string declarations(int loops, ShaderStage stage) {
    const std::string n = std::to_string(loops), limit = std::to_string(kLoopIterationLimit);
    return "int plumb_loopN[" + n + "]; bool plumb_loopRanPast; uniform int " + kLoopProbeUniform +
           "; out vec2 " + (stage == ShaderStage::Fragment ? kFragmentLoopFlag : kVertexLoopFlag) +
           "; bool plumb_loopGuard(int plumb_k, bool plumb_c) { "
           "if (!plumb_c) { plumb_loopN[plumb_k] = 0; return false; } "
           "if (plumb_loopN[plumb_k] >= " +
           limit +
           ") { plumb_loopN[plumb_k] = 0; "
           "plumb_loopRanPast = true; return false; } "
           "plumb_loopN[plumb_k] += 1; return true; } ";
}

// The new main, on one line after the program's last. The probe loop runs twice unless
// the driver's loop budget is spent: llvmpipe then leaves every loop after one iteration.
// Its bound is the uniform (0, GL 4.6 section 7.6) plus 2, which the compiler can neither
// unroll nor fold; a check after the user's loops could not work, since the compiler
// knows every value a loop can be left with.
std::string wrapperMain(int loops, ShaderStage stage) {
    std::string zero;
    for (int k = 0; k < loops; ++k) zero += "plumb_loopN[" + std::to_string(k) + "] = 0; ";
    const std::string probe = kLoopProbeUniform;
    return std::string("void main() { ") + zero + "plumb_loopRanPast = false; " +
           "plumb_userMain(); int plumb_probe = 0; "
           "for (int plumb_i = 0; plumb_i < " +
           probe + " + 2; ++plumb_i) plumb_probe += 1; " +
           (stage == ShaderStage::Fragment ? kFragmentLoopFlag : kVertexLoopFlag) +
           " = vec2(plumb_loopRanPast ? 1.0 : 0.0, plumb_probe != " + probe +
           " + 2 ? 1.0 : 0.0); }\n";
}

bool mentionsLoops(const std::string &text, const std::vector<GlslToken> &tokens) {
    for (const GlslToken &t : tokens) {
        if (t.kind == Kind::Directive) {
            for (const MacroToken &m : macroTokens(parseDirective(text, t).rest))
                if (m.s == "for" || m.s == "while" || m.s == "do") return true;
        } else if (t.kind == Kind::Identifier) {
            const std::string s = tokenText(text, t);
            if (s == "for" || s == "while" || s == "do") return true;
        }
    }
    return false;
}

}  // namespace

GuardedGlsl guardLoops(const std::string &original, ShaderStage stage,
                       const std::vector<std::string> &files) {
    const std::vector<GlslToken> originalTokens = tokenizeGlsl(original);
    if (!mentionsLoops(original, originalTokens)) return {original, 0};
    std::string text;
    try {
        bool changed = false;
        text = MacroExpander(original).run(changed);
    } catch (const Failure &f) {
        fail(original, originalTokens, files, f);
    }
    const std::vector<GlslToken> tokens = tokenizeGlsl(text);
    Parser parser(text, tokens);
    try {
        parser.parse();
    } catch (Failure &f) {
        // The parser reads every branch of a conditional: one that splits a block shows up
        // as a block that does not end, or a stray brace, later on. Name the first
        // conditional in a function instead.
        const size_t first = parser.firstFunction();
        const size_t functionStart = first == std::string::npos ? 0 : parser.codeToken(first).begin;
        for (const GlslToken &t : tokens)
            if (t.kind == Kind::Directive && t.begin >= functionStart) {
                const std::string name = parseDirective(text, t).name;
                if (name == "if" || name == "ifdef" || name == "ifndef") {
                    f = {t.begin, "#" + name +
                                      " in a function whose statements plumb "
                                      "cannot follow (" +
                                      f.why +
                                      "; plumb reads every branch "
                                      "of #if/#else: each must hold whole statements)"};
                    break;
                }
            }
        fail(text, tokens, files, f);
    }
    if (parser.loops() == 0) return {original, 0};

    std::vector<Edit> edits = parser.edits();
    // `main` becomes plumb_userMain (every use: a prototype too).
    for (const GlslToken &t : tokens)
        if (t.kind == Kind::Identifier && tokenText(text, t) == "main")
            edits.push_back({t.begin, t.end, "plumb_userMain"});
    const std::string decls = declarations(parser.loops(), stage);
    const size_t first = parser.firstFunction();
    if (first == std::string::npos)
        fail(text, tokens, files, {text.size(), "loops outside any function"});
    const size_t conditional = parser.outermostConditional(first);
    if (conditional == std::string::npos) {
        edits.push_back({parser.codeToken(first).begin, parser.codeToken(first).begin, decls});
    } else {
        // Before the #if that holds the first function, on lines of their own; the
        // #line makes the #if's line keep its number.
        const GlslToken &d = tokens[conditional];
        size_t lineStart = d.begin;
        while (lineStart > 0 && text[lineStart - 1] != '\n') --lineStart;
        const auto [line, string] = lineMap(text, tokens).at(d.line);
        edits.push_back(
            {lineStart, lineStart,
             decls + "\n#line " + std::to_string(line) + " " + std::to_string(string) + "\n"});
    }
    GuardedGlsl out;
    out.text = applyEdits(text, edits);
    if (!out.text.empty() && out.text.back() != '\n') out.text += '\n';
    out.text += wrapperMain(parser.loops(), stage);
    out.loops = parser.loops();
    return out;
}

void throwIfDidNotFinish(const LoopFlags &flags, const std::string &file) {
    if (flags.ranPastLimit)
        throw ProgramDidNotFinish("the program did not finish: a loop ran past " +
                                  std::to_string(kLoopIterationLimit) + " iterations (" + file +
                                  ")");
    if (flags.cutByDriver)
        throw ProgramDidNotFinish(
            "the program did not finish: the GL driver stopped a loop before its "
            "condition was false (llvmpipe stops the loops of one shader invocation "
            "after 65535 iterations in all) (" +
            file + ")");
}

}  // namespace plumb
