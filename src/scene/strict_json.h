// JSON as plumb's input files must be: RFC 8259 with names unique within an object.
// nlohmann::json::parse keeps the last of repeated names (RFC 8259 section 4 leaves it to
// the implementation), so `"roughness": 0.2, ..., "roughness": 0.9` would silently drop a
// value the user wrote; and a number too large for a double (`1e400`) is a bare library
// exception without a position. Here both are InputErrors naming the file, the key path
// ("objects[1].material.roughness") and, for syntax errors and overflows, line and column.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace plumb {

// Parses `text`, the contents of `file` (for messages). Throws InputError(file, ...):
// "malformed JSON at line L, column C (near 'objects[0].shape'): ...", "duplicate key
// 'camera.position'; ...", "number 1e400 at line L, column C (at 'camera.zfar') does not fit
// a double ...".
nlohmann::json parseStrictJson(const std::string &file, const std::string &text);

}  // namespace plumb
