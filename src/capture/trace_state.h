// The GL state an application set, replayed from its trace's calls up to a draw call, with
// the call that set each piece: what the state dump (state_dump.h) cannot say, since it
// holds values only. Covers what the application-side findings need: programs and their
// uniform locations and writes, texture units and bindings, texture objects (levels,
// formats, filters, mipmaps), and the last call of each fixed-function state setter.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "capture/trace_calls.h"

namespace plumb {

struct TextureLevel {
    int width = 0, height = 0;
    std::string internalFormat;  // "GL_SRGB8"
    uint64_t call = 0;           // the glTexImage* / glTexStorage* that made it
};

struct TextureObject {
    std::string target;  // GL_TEXTURE_2D, GL_TEXTURE_CUBE_MAP, ... (its first binding)
    // By image target (GL_TEXTURE_2D, or each cube face's) and level.
    std::map<std::string, std::map<int, TextureLevel>> images;
    std::string minFilter = "GL_NEAREST_MIPMAP_LINEAR";  // GL 4.6 table 23.18's default
    uint64_t minFilterCall = 0;                          // 0: never set
    uint64_t mipmapCall = 0;                             // the last glGenerateMipmap
    int baseLevel = 0, maxLevel = 1000;
    uint64_t createCall = 0;  // its first glBindTexture
};

struct UnitBinding {
    unsigned texture = 0;
    uint64_t call = 0;  // the glBindTexture that bound it
};

struct ProgramRecord {
    std::map<std::string, int> locations;  // uniform name -> location the app asked for
    std::map<std::string, uint64_t> locationCalls;
    std::map<int, uint64_t> writes;  // location -> the last glUniform* to it
    uint64_t linkCall = 0, useCall = 0;
};

struct BufferObject {
    uint64_t dataCall = 0;  // the last glBufferData (its blob holds the contents)
    long long size = 0;
};

// One vertex attribute array as glVertexAttribPointer set it (GL 4.6 section 10.3.2).
struct VertexAttribute {
    unsigned buffer = 0;  // the GL_ARRAY_BUFFER bound at the call
    int size = 4;
    std::string type;  // "GL_FLOAT", ...
    bool normalized = false;
    long long stride = 0, offset = 0;  // bytes; stride 0: tightly packed
    bool enabled = false;
    uint64_t call = 0;
};

class TraceState {
  public:
    void apply(const TraceCall &call);

    unsigned currentProgram = 0;
    int activeUnit = 0;
    uint64_t activeUnitCall = 0;
    std::map<int, std::map<std::string, UnitBinding>> units;  // unit -> target -> binding
    std::map<unsigned, TextureObject> textures;
    std::map<unsigned, ProgramRecord> programs;
    unsigned drawFramebuffer = 0;
    unsigned currentVao = 0;
    std::map<std::string, unsigned> boundBuffers;   // target -> buffer (not the element one)
    std::map<unsigned, unsigned> vaoElementBuffer;  // vertex array -> its element buffer
    // vertex array -> attribute index -> its array (the vertex array's state, like the
    // element binding)
    std::map<unsigned, std::map<int, VertexAttribute>> vaoAttributes;
    std::map<unsigned, BufferObject> buffers;
    // The element buffer of the current vertex array, 0 when none.
    unsigned elementBuffer() const;
    // The last call of each state setter, by function name ("glDepthFunc", "glColorMask",
    // "glViewport", "glCullFace"); glEnable / glDisable by capability ("GL_DEPTH_TEST").
    std::map<std::string, TraceCall> lastSet;

    // The texture bound to `unit` for `target`, nullptr when none.
    const TextureObject *bound(int unit, const std::string &target,
                               const UnitBinding **binding = nullptr) const;

  private:
    TextureObject *boundForImage(const std::string &imageTarget);
};

// The cube map face targets in GL order (+X -X +Y -Y +Z -Z, GL 4.6 table 8.19).
extern const char *const kCubeFaceTargets[6];

// "GL_TEXTURE_CUBE_MAP_POSITIVE_X" -> "GL_TEXTURE_CUBE_MAP"; other targets as they are.
std::string bindingTarget(const std::string &imageTarget);
// A call as apitrace prints it: "glUniform1i(location = 4, v0 = 0)".
std::string describeCall(const TraceCall &call);

}  // namespace plumb
