// The report of `plumb capture`: capture.json (every finding with its calls, every draw with
// its program, samplers and uniforms) and index.html (the frame the application drew, the
// findings, each draw's state with its textures).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "capture/capture_session.h"

namespace plumb {

nlohmann::json captureJson(const CaptureResult &r);
std::string captureHtml(const CaptureResult &r);

}  // namespace plumb
