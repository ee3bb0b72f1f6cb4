#include "diagnose/inputs_check.h"

#include <cmath>
#include <sstream>

#include "integrators/aov.h"
#include "raster/egl_context.h"

namespace plumb {

namespace {

const Image *layer(const std::vector<ExrLayer> &layers, const std::string &name) {
    for (const ExrLayer &l : layers)
        if (l.name == name) return &l.image;
    return nullptr;
}

double angleDegrees(const float *a, const float *b) {
    const glm::vec3 u(a[0], a[1], a[2]), v(b[0], b[1], b[2]);
    const float lu = glm::length(u), lv = glm::length(v);
    if (lu == 0.f || lv == 0.f) return lu == lv ? 0.0 : 180.0;
    const float c = glm::clamp(glm::dot(u, v) / (lu * lv), -1.f, 1.f);
    return glm::degrees(std::acos(double(c)));
}

}  // namespace

std::vector<Finding> checkInputs(const GlContext &gl, const Scene &scene, const Camera &camera,
                                 const EmbreeScene &accel, const IblTables *tables,
                                 const RasterOptions &raster, Warnings &warnings,
                                 const InputTolerances &tol) {
    RasterOptions ro = raster;
    ro.layers = true;
    ro.ssaa = 1;
    const RasterResult gl1 = renderRaster(gl, scene, camera, tables, ro, warnings);
    RenderOptions o;
    o.quiet = true;
    RenderStats stats;
    const RenderContext ctx{scene, camera, accel, nullptr, tables};
    const Film film = AovIntegrator(o).render(ctx, o, stats);
    const auto &ref = film.layers();

    const Image *idG = layer(gl1.layers, "objectId"), *idR = layer(ref, "objectId");
    if (!idG || !idR) return {};
    struct Count {
        size_t bad = 0;
        double worst = 0;
    };
    Count mesh, normal, tangent, uv;
    size_t geometry = 0;
    const Image *NG = layer(gl1.layers, "N"), *NR = layer(ref, "N");
    const Image *TG = layer(gl1.layers, "T"), *TR = layer(ref, "T");
    const Image *UG = layer(gl1.layers, "uv"), *UR = layer(ref, "uv");
    const Image *DG = layer(gl1.layers, "depth"), *DR = layer(ref, "depth");
    for (int y = 0; y < camera.height(); ++y)
        for (int x = 0; x < camera.width(); ++x) {
            const float a = idG->at(x, y)[0], b = idR->at(x, y)[0];
            if (a < 0 && b < 0) continue;
            ++geometry;
            const double dz = DG && DR ? std::abs(DG->at(x, y)[0] - DR->at(x, y)[0]) /
                                             std::max(1e-6f, std::abs(DR->at(x, y)[0]))
                                       : 0.0;
            if (a != b || !(dz <= tol.depthRelative)) {
                ++mesh.bad;
                continue;
            }
            if (NG && NR) {
                const double e = angleDegrees(NG->at(x, y), NR->at(x, y));
                if (e > tol.normalDegrees) ++normal.bad, normal.worst = std::max(normal.worst, e);
            }
            if (TG && TR) {
                double e = angleDegrees(TG->at(x, y), TR->at(x, y));
                if (TG->at(x, y)[3] * TR->at(x, y)[3] < 0) e = 180.0;  // handedness differs
                if (e > tol.tangentDegrees)
                    ++tangent.bad, tangent.worst = std::max(tangent.worst, e);
            }
            if (UG && UR) {
                const double e = std::max(std::abs(UG->at(x, y)[0] - UR->at(x, y)[0]),
                                          std::abs(UG->at(x, y)[1] - UR->at(x, y)[1]));
                if (e > tol.uv) ++uv.bad, uv.worst = std::max(uv.worst, e);
            }
        }
    std::vector<Finding> out;
    auto add = [&](const Count &c, const char *id, const std::string &what) {
        if (geometry == 0 || double(c.bad) / double(geometry) <= tol.share) return;
        Finding f;
        f.id = id;
        f.stage = "inputs";
        f.errorBefore = double(c.bad) / double(geometry);
        std::ostringstream e;
        e.precision(3);
        e << what << " differ on " << c.bad << " of " << geometry
          << " geometry pixels between the GL harness's layers and the path tracer's";
        if (c.worst > 0) e << " (worst " << c.worst << ")";
        e << ": the two renderers were not given the same inputs, so formula findings below "
             "may be unreliable.";
        f.evidence = e.str();
        out.push_back(f);
    };
    add(mesh, "mesh-mismatch", "object ids or depths (the mesh as rasterised)");
    add(normal, "normal-mismatch", "shading normals (degrees)");
    add(tangent, "tangent-mismatch", "tangent frames (degrees)");
    add(uv, "uv-mismatch", "texture coordinates");
    return out;
}

}  // namespace plumb
