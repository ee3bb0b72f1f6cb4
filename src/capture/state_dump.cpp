#include "capture/state_dump.h"

#include <cctype>

#include <optional>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "image/image_io.h"

namespace plumb {

std::optional<std::string> decodeBase64(const std::string &text) {
    std::string out;
    unsigned buffer = 0;
    int bits = 0;
    for (const char c : text) {
        int v;
        if (c >= 'A' && c <= 'Z')
            v = c - 'A';
        else if (c >= 'a' && c <= 'z')
            v = c - 'a' + 26;
        else if (c >= '0' && c <= '9')
            v = c - '0' + 52;
        else if (c == '+')
            v = 62;
        else if (c == '/')
            v = 63;
        else if (c == '=' || c == '\n' || c == '\r' || c == ' ' || c == '\t')
            continue;
        else
            return std::nullopt;
        buffer = (buffer << 6) | unsigned(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(char((buffer >> bits) & 0xff));
        }
    }
    return out;
}

namespace {

// A float image as glretrace writes it: a PFM header ("PF" RGB or "Pf" grey, width, height,
// scale) and the rows in file order, the first row first, like its PNGs. glretrace writes
// scale 1, which the PFM convention reads as big-endian rows from the bottom, but its data
// are little-endian, in the same row order as its PNGs: measured on a GL_RGB32F texture
// whose rows hold known values (docs/CAPTURE.md). A PFM reader that follows the convention
// (OpenImageIO's) reads garbage from it, so it is read here as written.
std::optional<Image> readGlretracePfm(const std::string &data) {
    if (data.size() < 3 || data[0] != 'P' || (data[1] != 'F' && data[1] != 'f'))
        return std::nullopt;
    const int channels = data[1] == 'F' ? 3 : 1;
    size_t at = 2;
    std::string fields[3];
    for (std::string &f : fields) {
        while (at < data.size() && std::isspace(static_cast<unsigned char>(data[at]))) ++at;
        while (at < data.size() && !std::isspace(static_cast<unsigned char>(data[at])))
            f += data[at++];
    }
    ++at;  // the single white space character before the data
    const int width = std::atoi(fields[0].c_str()), height = std::atoi(fields[1].c_str());
    if (width <= 0 || height <= 0 || fields[2].empty()) return std::nullopt;
    const size_t count = size_t(width) * size_t(height) * size_t(channels);
    if (at > data.size() || data.size() - at < count * 4) return std::nullopt;
    Image image(width, height, channels);
    std::memcpy(image.pixels.data(), data.data() + at, count * 4);  // little-endian hosts
    return image;
}

}  // namespace

Image DumpImage::decode(const std::string &name) const {
    const bool pfm = encoded.rfind("PF", 0) == 0 || encoded.rfind("Pf", 0) == 0;
    std::optional<Image> read = pfm ? readGlretracePfm(encoded) : std::nullopt;
    if (pfm && !read) throw InputError(name, "a float image of the state dump is not a whole PFM");
    Image image =
        read ? std::move(*read) : readImageFromMemory(encoded.data(), encoded.size(), name);
    if (bottomUp) {
        const size_t row = size_t(image.width) * size_t(image.channels);
        for (int y = 0; y < image.height / 2; ++y)
            std::swap_ranges(image.pixels.begin() + ptrdiff_t(row * size_t(y)),
                             image.pixels.begin() + ptrdiff_t(row * size_t(y + 1)),
                             image.pixels.begin() + ptrdiff_t(row * size_t(image.height - 1 - y)));
    }
    return image;
}

namespace {

// Escapes the control characters that appear raw inside the dump's strings, and quotes the
// non-finite numbers.
std::string escapeControlCharacters(const std::string &text) {
    std::string out;
    out.reserve(text.size());
    bool inString = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (inString && c == '\\' && i + 1 < text.size()) {
            out += text[i];
            out += text[++i];
            continue;
        }
        if (c == '"') inString = !inString;
        // glretrace writes NaN, Infinity and -Infinity bare (as Python's json does); strict JSON
        // has no such numbers: they become the strings "NaN", "Infinity", "-Infinity".
        const char *bare = nullptr;
        if (!inString)
            for (const char *word : {"-Infinity", "Infinity", "NaN"})
                if (!bare && text.compare(i, std::strlen(word), word) == 0) bare = word;
        if (bare) {
            out += std::string("\"") + bare + "\"";
            i += std::strlen(bare) - 1;
            continue;
        }
        if (inString && c < 0x20) {
            static const char *kHex = "0123456789abcdef";
            out += "\\u00";
            out += kHex[c >> 4];
            out += kHex[c & 15];
        } else {
            out += char(c);
        }
    }
    return out;
}

std::map<std::string, DumpImage> images(const nlohmann::json &object, const std::string &name,
                                        bool bottomUp) {
    std::map<std::string, DumpImage> out;
    if (!object.is_object()) return out;
    for (const auto &[key, value] : object.items()) {
        if (!value.is_object() || value.value("__class__", "") != "image") continue;
        DumpImage d;
        d.width = value.value("__width__", 0);
        d.height = value.value("__height__", 0);
        d.format = value.value("__format__", "");
        d.bottomUp = bottomUp;
        const std::optional<std::string> bytes = decodeBase64(value.value("__data__", ""));
        if (!bytes) throw InputError(name, "the image \"" + key + "\" is not valid base64");
        d.encoded = *bytes;
        out[key] = std::move(d);
    }
    return out;
}

}  // namespace

StateDump parseStateDump(const std::string &text, const std::string &name) {
    nlohmann::json j = nlohmann::json::parse(escapeControlCharacters(text), nullptr, false);
    if (j.is_discarded() || !j.is_object())
        throw InputError(name, "not a glretrace JSON state dump (it does not parse as JSON)");
    StateDump d;
    if (j.contains("shaders") && j["shaders"].is_object())
        for (const auto &[stage, source] : j["shaders"].items())
            if (source.is_string()) d.shaders[stage] = source.get<std::string>();
    if (j.contains("uniforms") && j["uniforms"].is_object()) d.uniforms = j["uniforms"];
    if (j.contains("parameters") && j["parameters"].is_object()) d.parameters = j["parameters"];
    if (j.contains("buffers") && j["buffers"].is_object()) d.buffers = j["buffers"];
    if (j.contains("textures")) d.textures = images(j["textures"], name, true);
    if (j.contains("framebuffer")) d.framebuffer = images(j["framebuffer"], name, false);
    return d;
}

StateDump readStateDump(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot read the state dump");
    std::stringstream s;
    s << in.rdbuf();
    return parseStateDump(s.str(), path);
}

const DumpImage *StateDump::texture(int unit, const std::string &imageTarget, int level) const {
    const auto it = textures.find("GL_TEXTURE" + std::to_string(unit) + ", " + imageTarget +
                                  ", level = " + std::to_string(level));
    return it == textures.end() ? nullptr : &it->second;
}

int StateDump::levels(int unit, const std::string &imageTarget) const {
    int n = 0;
    while (texture(unit, imageTarget, n)) ++n;
    return n;
}

const nlohmann::json *StateDump::uniform(const std::string &name) const {
    for (const std::string &key : {name, name + "[0]"})
        if (uniforms.contains(key)) return &uniforms[key];
    return nullptr;
}

std::vector<double> uniformNumbers(const nlohmann::json &v) {
    std::vector<double> out;
    if (v.is_number())
        out.push_back(v.get<double>());
    else if (v.is_string())
        out.push_back(v == "NaN" ? std::nan("") : v == "-Infinity" ? -HUGE_VAL : HUGE_VAL);
    else if (v.is_array())
        for (const auto &e : v) {
            const std::vector<double> inner = uniformNumbers(e);
            out.insert(out.end(), inner.begin(), inner.end());
        }
    return out;
}

std::optional<glm::dmat4> uniformMat4(const nlohmann::json &v) {
    const std::vector<double> f = uniformNumbers(v);
    if (f.size() != 16) return std::nullopt;
    glm::dmat4 m;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[c][r] = f[size_t(c * 4 + r)];
    return m;
}

std::optional<glm::dmat3> uniformMat3(const nlohmann::json &v) {
    const std::vector<double> f = uniformNumbers(v);
    if (f.size() == 16) return glm::dmat3(*uniformMat4(v));
    if (f.size() != 9) return std::nullopt;
    glm::dmat3 m;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) m[c][r] = f[size_t(c * 3 + r)];
    return m;
}

const DumpImage *StateDump::colourBuffer() const {
    for (const char *k :
         {"GL_COLOR_ATTACHMENT0", "GL_BACK", "GL_BACK_LEFT", "GL_FRONT", "GL_FRONT_LEFT"}) {
        const auto it = framebuffer.find(k);
        if (it != framebuffer.end()) return &it->second;
    }
    return nullptr;
}

}  // namespace plumb
