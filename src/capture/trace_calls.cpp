#include "capture/trace_calls.h"

#include <cctype>
#include <cstdlib>

namespace plumb {

const std::string *TraceCall::arg(const std::string &key) const {
    for (const auto &[k, v] : args)
        if (k == key) return &v;
    return nullptr;
}

long long TraceCall::integer(const std::string &key, long long fallback) const {
    const std::string *v = arg(key);
    if (!v || v->empty()) return fallback;
    char *end = nullptr;
    const long long n = std::strtoll(v->c_str(), &end, 0);
    return end && *end == '\0' ? n : fallback;
}

std::string TraceCall::text(const std::string &key) const {
    const std::string *v = arg(key);
    if (!v) return "";
    std::string s = *v;
    if (!s.empty() && s[0] == '&') s.erase(0, 1);  // a pointer to a string: &"..."
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
    return s;
}

namespace {

// The index just past the value starting at `i`: up to the next top-level ',' or the
// closing ')' of the argument list, skipping strings and nested brackets.
size_t valueEnd(const std::string &s, size_t i) {
    int depth = 0;
    for (; i < s.size(); ++i) {
        const char c = s[i];
        if (c == '"') {
            for (++i; i < s.size() && s[i] != '"'; ++i)
                if (s[i] == '\\') ++i;
        } else if (c == '{' || c == '(' || c == '[') {
            ++depth;
        } else if (c == '}' || c == ']' || (c == ')' && depth > 0)) {
            --depth;
        } else if ((c == ',' || c == ')') && depth == 0) {
            return i;
        }
    }
    return i;
}

std::string trimmed(const std::string &s) {
    size_t b = s.find_first_not_of(' '), e = s.find_last_not_of(' ');
    return b == std::string::npos ? "" : s.substr(b, e + 1 - b);
}

}  // namespace

bool parseTraceCall(const std::string &line, TraceCall &call) {
    size_t i = 0;
    while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
    if (i == 0 || i >= line.size() || line[i] != ' ') return false;
    call = TraceCall{};
    call.number = std::strtoull(line.substr(0, i).c_str(), nullptr, 10);
    size_t nameBegin = i + 1;
    if (nameBegin < line.size() && line[nameBegin] == '@') {  // a thread id: "@0 "
        nameBegin = line.find(' ', nameBegin);
        if (nameBegin == std::string::npos) return false;
        ++nameBegin;
    }
    const size_t open = line.find('(', nameBegin);
    if (open == std::string::npos) return false;
    call.name = line.substr(nameBegin, open - nameBegin);
    if (call.name.empty() || call.name.find(' ') != std::string::npos) return false;
    size_t p = open + 1;
    while (p < line.size() && line[p] != ')') {
        const size_t end = valueEnd(line, p);
        const std::string item = trimmed(line.substr(p, end - p));
        const size_t eq = item.find(" = ");
        if (!item.empty()) {
            if (eq == std::string::npos)
                call.args.emplace_back("", item);
            else
                call.args.emplace_back(item.substr(0, eq), item.substr(eq + 3));
        }
        p = end;
        if (p < line.size() && line[p] == ',') ++p;
    }
    if (p < line.size()) {
        const size_t eq = line.find(" = ", p);
        if (eq != std::string::npos) call.result = trimmed(line.substr(eq + 3));
    }
    return true;
}

std::vector<TraceCall> parseTraceDump(std::istream &in) {
    std::vector<TraceCall> calls;
    std::string line;
    TraceCall c;
    while (std::getline(in, line))
        if (parseTraceCall(line, c)) calls.push_back(std::move(c));
    return calls;
}

std::vector<double> printedNumbers(const std::string &value) {
    std::vector<double> out;
    const char *s = value.c_str();
    while (*s) {
        char *end = nullptr;
        if (std::isdigit(static_cast<unsigned char>(*s)) || *s == '-' || *s == '+' || *s == '.') {
            const double v = std::strtod(s, &end);
            if (end != s) {
                out.push_back(v);
                s = end;
                continue;
            }
        }
        ++s;
    }
    return out;
}

bool endsFrame(const std::string &name) {
    return name == "glXSwapBuffers" || name == "eglSwapBuffers" || name == "wglSwapBuffers" ||
           name == "eglSwapBuffersWithDamageKHR" || name == "eglSwapBuffersWithDamageEXT" ||
           name == "CGLFlushDrawable" || name == "glFrameTerminatorGREMEDY";
}

bool isDrawCall(const std::string &name) {
    return name.rfind("glDraw", 0) == 0 || name.rfind("glMultiDraw", 0) == 0;
}

bool writesFramebuffer(const std::string &name) {
    return name == "glClear" || name.rfind("glClearBuffer", 0) == 0 ||
           name.rfind("glClearNamedFramebuffer", 0) == 0 ||
           name.rfind("glBlitFramebuffer", 0) == 0 ||
           name.rfind("glBlitNamedFramebuffer", 0) == 0 || name == "glBindFramebuffer" ||
           name.rfind("glCopyImageSubData", 0) == 0 || isDrawCall(name) || endsFrame(name);
}

std::vector<TraceFrame> splitFrames(const std::vector<TraceCall> &calls) {
    std::vector<TraceFrame> frames;
    TraceFrame f;
    for (size_t i = 0; i < calls.size(); ++i) {
        if (isDrawCall(calls[i].name)) f.draws.push_back(i);
        if (endsFrame(calls[i].name)) {
            f.end = i + 1;
            frames.push_back(f);
            f = TraceFrame{};
            f.first = i + 1;
        }
    }
    if (!f.draws.empty()) {
        f.end = calls.size();
        frames.push_back(f);
    }
    return frames;
}

}  // namespace plumb
