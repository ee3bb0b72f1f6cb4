// Diagnosis of the vertex stage on its own (docs/DIAGNOSIS.md "The vertex stage", decision
// 12). The hypotheses of the later stages re-shade the reference's own geometry, so a
// vertex shader that places, orients or maps a surface wrongly is out of their reach. This
// stage runs the user's vertex shader itself (raster/vertex_capture.h) on vertices and
// transforms chosen to tell every form apart, whatever the scene: a model matrix with a
// rotation, a translation and an uneven scale, a camera off every axis, tangents of both
// handednesses. gl_Position and each varying the fragment stage reads are held against the
// reference's quantities and their known wrong forms (model * position, position alone,
// view * model * position, normalMatrix * normal, mat3(model) * normal, ...): a varying
// that equals a wrong form to float precision, and no right one, is a finding.
#pragma once

#include <string>
#include <vector>

#include "diagnose/finding.h"
#include "raster/raster_renderer.h"

namespace plumb {

class GlContext;

struct VertexStage {
    bool judged = false;  // false: not captured (why in `note`; none for a skybox program)
    std::string note;
    // gl_Position is not projection * view * model * position: the images show other
    // surfaces than the reference's, so the shading cannot be judged on them.
    bool positionWrong = false;
    std::string position;  // what gl_Position equals: "projection * view * model * position"
    // Each captured varying and what it equals ("vNormal = the world normal (normalMatrix *
    // normal)"), or that it matches no form.
    std::vector<std::string> varyings;
    std::vector<Finding> findings;  // stage "vertex stage" or the family's own
    // Per finding (same index): the assignment that is wrong and what it should be, in the
    // program's own names (glsl_edit.h applies it, the diagnosis verifies it); `target` "" when
    // plumb cannot write the edit.
    struct Edit {
        std::string target;       // "gl_Position", or the varying's name ("vNormal"; a block
                                  // member's own name, "Normal" of "VS_OUT.Normal")
        std::string replacement;  // the right-hand side; "$" stands for the old one
        std::vector<std::string> declare;  // uniforms it reads: "uniform mat4 model;"
    };
    std::vector<Edit> edits;
    // Entries this stage measured right on its own transforms, whatever the scene shows:
    // "normal-matrix-missing" when a varying is the world normal.
    std::vector<std::string> measuredRight;
};

// Captures and judges the vertex stage of the program of `o` (the user's files or a
// reference program).
VertexStage judgeVertexStage(const GlContext &gl, const RasterOptions &o);

}  // namespace plumb
