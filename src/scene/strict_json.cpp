#include "scene/strict_json.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <vector>

#include "core/error.h"

namespace plumb {

namespace {

using json = nlohmann::json;

// A SAX consumer (nlohmann's json_sax interface) that builds the value as the DOM parser
// does, remembering where it is: the stack of open objects and arrays and each object's
// names so far, so that every error can name its key path. (nlohmann gives a position only
// to parse errors; a duplicate key is named by its path alone.)
class StrictBuilder {
  public:
    StrictBuilder(const std::string &file, const std::string &text, json &root)
        : file_(file), text_(text), root_(root) {}

    bool null() { return put(nullptr); }
    bool boolean(bool v) { return put(v); }
    bool number_integer(json::number_integer_t v) { return put(v); }
    bool number_unsigned(json::number_unsigned_t v) { return put(v); }
    bool number_float(json::number_float_t v, const std::string &) { return put(v); }
    bool string(std::string &v) { return put(v); }
    bool binary(json::binary_t &v) { return put(json::binary(v)); }

    bool start_object(std::size_t) { return open(json::object()); }
    bool start_array(std::size_t) { return open(json::array()); }
    bool end_object() { return close(); }
    bool end_array() { return close(); }

    bool key(std::string &k) {
        Frame &f = frames_.back();
        if (!f.names.insert(k).second)
            throw InputError(file_, "duplicate key '" + path(k) +
                                        "'; a key may appear once per object (RFC 8259 "
                                        "section 4: the last would silently win)");
        f.key = k;
        return true;
    }

    bool parse_error(std::size_t position, const std::string &token, const json::exception &e) {
        const std::string where = lineColumn(position);
        // nlohmann's messages start "[json.exception.parse_error.101] parse error at line
        // L, column C: ..."; keep the part after "C: " (the position is said here).
        std::string msg = e.what();
        const size_t bracket = msg.find("] ");
        if (bracket != std::string::npos) msg = msg.substr(bracket + 2);
        const size_t colon = msg.find(": ");
        if (msg.rfind("parse error", 0) == 0 && colon != std::string::npos)
            msg = msg.substr(colon + 2);
        if (e.id == 406)  // out_of_range.406: a number overflows a double
            // At the number's first character: `position` is just past its last one.
            throw InputError(file_,
                             "number " + printable(token) + " at " +
                                 lineColumn(position - std::min(position, token.size()) + 1) +
                                 pathText("at") +
                                 " does not fit a double (its magnitude is above 1.8e308)");
        throw InputError(file_, "malformed JSON at " + where + pathText("near") + ": " +
                                    printable(oneLine(msg)));
    }

  private:
    struct Frame {
        json *value;
        std::set<std::string> names;  // objects: the names so far
        std::string key;              // objects: the current name
    };

    template <class V>
    json *place(V &&v) {
        if (frames_.empty()) {
            root_ = json(std::forward<V>(v));
            return &root_;
        }
        json &parent = *frames_.back().value;
        if (parent.is_array()) {
            parent.push_back(json(std::forward<V>(v)));
            return &parent.back();
        }
        json &slot = parent[frames_.back().key];
        slot = json(std::forward<V>(v));
        return &slot;
    }
    template <class V>
    bool put(V &&v) {
        place(std::forward<V>(v));
        return true;
    }
    bool open(json v) {
        frames_.push_back({place(std::move(v)), {}, {}});
        return true;
    }
    bool close() {
        frames_.pop_back();
        return true;
    }

    // "objects[1].material.roughness": the frames' names and indices, then `last` (a key
    // being added to the innermost object).
    std::string path(const std::string &last = "") const {
        std::string p;
        for (size_t i = 0; i < frames_.size(); ++i) {
            const Frame &f = frames_[i];
            const bool innermost = i + 1 == frames_.size();
            if (f.value->is_array()) {
                // The element being parsed is the next one.
                const size_t index = f.value->size() - (innermost ? 0 : 1);
                p += "[" + std::to_string(index) + "]";
            } else {
                const std::string &k = innermost && !last.empty() ? last : f.key;
                if (k.empty()) break;
                p += (p.empty() ? "" : ".") + k;
            }
        }
        return p;
    }
    // " (near 'objects[0].shape')": a syntax error lies near the last key read; a number
    // that overflows is the value "at" its key.
    std::string pathText(const char *how) const {
        const std::string p = path();
        return p.empty() ? "" : std::string(" (") + how + " '" + p + "')";
    }
    // nlohmann quotes the bytes it read, which in a malformed file need not be UTF-8 or
    // printable: shown as \xNN so that the message stays one clean line.
    static std::string printable(const std::string &s) {
        std::string out;
        for (unsigned char c : s) {
            if (c >= 0x20 && c < 0x7f) {
                out += char(c);
            } else {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\x%02x", c);
                out += buf;
            }
        }
        return out;
    }
    // nlohmann's position is the count of bytes read, the offending token's last one.
    std::string lineColumn(std::size_t position) const {
        size_t line = 1, column = 0;
        for (size_t i = 0; i < position && i < text_.size(); ++i) {
            if (text_[i] == '\n')
                ++line, column = 0;
            else
                ++column;
        }
        return "line " + std::to_string(line) + ", column " + std::to_string(column);
    }

    const std::string &file_;
    const std::string &text_;
    json &root_;
    std::vector<Frame> frames_;
};

}  // namespace

json parseStrictJson(const std::string &file, const std::string &text) {
    json root;
    StrictBuilder builder(file, text, root);
    json::sax_parse(text, &builder);
    return root;
}

}  // namespace plumb
