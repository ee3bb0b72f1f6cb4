// Writes the procedural textures of the bundled default scene (scenes/default/):
//   checker.png   sRGB colour: a checkerboard tinted red along +u and green along +v, so
//                 that a flipped or swapped texture coordinate shows at a glance.
//   bumps.png     a tangent-space normal map (OpenGL / glTF convention, +Y up in the
//                 image) of round bumps on a grid, derived from a height field.
// Usage: make_default_textures OUT_DIR
#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

bool write(const std::string &path, int w, int h, const std::vector<unsigned char> &px) {
    auto out = OIIO::ImageOutput::create(path);
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
    if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, px.data())) {
        std::fprintf(stderr, "make_default_textures: cannot write %s\n", path.c_str());
        return false;
    }
    out->close();
    return true;
}

unsigned char q(double v) {
    return (unsigned char)std::lround(std::fmin(std::fmax(v, 0.0), 1.0) * 255.0);
}

// sRGB encoding of a linear value (IEC 61966-2-1).
double srgb(double l) {
    return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
}

// Height of a grid of `cells` x `cells` round bumps (radius 0.35 cell) at (u, v) in [0, 1].
double height(double u, double v, int cells) {
    double x = std::fmod(u * cells, 1.0) - 0.5, y = std::fmod(v * cells, 1.0) - 0.5;
    double r2 = (x * x + y * y) / (0.35 * 0.35);
    return r2 < 1.0 ? 0.12 * std::sqrt(1.0 - r2) : 0.0;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_default_textures OUT_DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    const int n = 256;
    std::vector<unsigned char> checker(n * n * 3), bumps(n * n * 3);
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            double u = (x + 0.5) / n, v = (y + 0.5) / n;
            bool dark = ((x / 32) + (y / 32)) % 2;
            double base = dark ? 0.08 : 0.7;
            double rgb[3] = {base * (0.55 + 0.45 * u), base * (0.55 + 0.45 * v), base * 0.55};
            for (int k = 0; k < 3; ++k) checker[(y * n + x) * 3 + k] = q(srgb(rgb[k]));
            // Central differences of the height field in texture space. The tangent-space
            // surface is (u, -v, h) (v runs down the image, +Y up), so the normal is
            // proportional to (-dh/du, +dh/dv, 1) in units of one texture width.
            const double e = 0.5 / n;
            double dhdu = (height(u + e, v, 4) - height(u - e, v, 4)) / (2 * e) / 4.0;
            double dhdv = (height(u, v + e, 4) - height(u, v - e, 4)) / (2 * e) / 4.0;
            double nx = -dhdu, ny = dhdv, nz = 1.0, len = std::sqrt(nx * nx + ny * ny + nz * nz);
            double nn[3] = {nx / len, ny / len, nz / len};
            for (int k = 0; k < 3; ++k) bumps[(y * n + x) * 3 + k] = q(nn[k] * 0.5 + 0.5);
        }
    }
    bool ok = write(dir + "/checker.png", n, n, checker) && write(dir + "/bumps.png", n, n, bumps);
    return ok ? 0 : 1;
}
