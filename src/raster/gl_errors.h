// GL device errors (docs/VERDICTS.md "Verdicts fail closed": a device error is a failure with its
// reason, never a pass). GL reports errors only when asked (GL 4.6 section 2.3.1,
// glGetError), so the GL code asks after every upload, draw and read-back; an error there
// (GL_OUT_OF_MEMORY above all) or an incomplete framebuffer throws DeviceError (core/error.h),
// one line, exit 2. Where KHR_debug is available (GL 4.3 core, or the extension) the
// driver's own text of the error is kept and added to the message.
#pragma once

#include <string>

namespace plumb {

// Installs the KHR_debug callback on the current context (errors only, synchronous).
// Does nothing without KHR_debug.
void installGlDebugMessages();

// Throws DeviceError naming `what` ("uploading the scene") when GL has an error pending;
// clears all pending errors either way.
void checkGlErrors(const std::string &what);

// Throws DeviceError unless the bound draw framebuffer is complete (GL 4.6 section 9.4.2).
void checkFramebufferComplete(const std::string &what);

}  // namespace plumb
