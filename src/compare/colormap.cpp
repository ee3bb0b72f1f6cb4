#include "compare/colormap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace plumb {

namespace {

// matplotlib's _viridis_data entries 0, 16, ..., 240 and 255.
constexpr float kViridis[17][3] = {
    {0.267004f, 0.004874f, 0.329415f}, {0.282327f, 0.094955f, 0.417331f},
    {0.278826f, 0.175490f, 0.483397f}, {0.258965f, 0.251537f, 0.524736f},
    {0.229739f, 0.322361f, 0.545706f}, {0.199430f, 0.387607f, 0.554642f},
    {0.172719f, 0.448791f, 0.557885f}, {0.149039f, 0.508051f, 0.557250f},
    {0.127568f, 0.566949f, 0.550556f}, {0.120638f, 0.625828f, 0.533488f},
    {0.157851f, 0.683765f, 0.501686f}, {0.246070f, 0.738910f, 0.452024f},
    {0.369214f, 0.788888f, 0.382914f}, {0.515992f, 0.831158f, 0.294279f},
    {0.678489f, 0.863742f, 0.189503f}, {0.845561f, 0.887322f, 0.099702f},
    {0.993248f, 0.906157f, 0.143936f}};

// matplotlib's _magma_data entries 0, 16, ..., 240 and 255.
constexpr float kMagma[17][3] = {
    {0.001462f, 0.000466f, 0.013866f}, {0.039608f, 0.031090f, 0.133515f},
    {0.113094f, 0.065492f, 0.276784f}, {0.211718f, 0.061992f, 0.418647f},
    {0.316654f, 0.071690f, 0.485380f}, {0.414709f, 0.110431f, 0.504662f},
    {0.512831f, 0.148179f, 0.507648f}, {0.613617f, 0.181811f, 0.498536f},
    {0.716387f, 0.214982f, 0.475290f}, {0.816914f, 0.255895f, 0.436461f},
    {0.904281f, 0.319610f, 0.388137f}, {0.960949f, 0.418323f, 0.359630f},
    {0.986700f, 0.535582f, 0.382210f}, {0.996096f, 0.653659f, 0.446213f},
    {0.996898f, 0.769591f, 0.534892f}, {0.992440f, 0.884330f, 0.640099f},
    {0.987053f, 0.991438f, 0.749504f}};

// Linear interpolation in a 17-entry table whose control point i sits at entry 16 i of
// 255 (the last, 16, at 255).
Rgb listed(const float (&table)[17][3], double t) {
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
    const double e = t * 255.0;
    int i = std::min(int(e / 16.0), 15);
    const double a = i * 16.0, b = i == 15 ? 255.0 : a + 16.0;
    const double f = std::clamp((e - a) / (b - a), 0.0, 1.0);
    Rgb c;
    for (int k = 0; k < 3; ++k) c[k] = float(table[i][k] + f * (table[i + 1][k] - table[i][k]));
    return c;
}

// 3x5 glyphs, one row per entry, bit 2 the leftmost column.
struct Glyph {
    char c;
    uint8_t rows[5];
};
constexpr Glyph kFont[] = {{'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}},
                           {'3', {7, 1, 7, 1, 7}}, {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}},
                           {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 1, 1}}, {'8', {7, 5, 7, 5, 7}},
                           {'9', {7, 5, 7, 1, 7}}, {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}},
                           {'+', {0, 2, 7, 2, 0}}, {'e', {0, 7, 7, 4, 7}}, {' ', {0, 0, 0, 0, 0}}};

constexpr int kBand = 34;  // rows of the colour bar band below the map
constexpr int kMargin = 6;
constexpr Rgb kGrey = {0.5f, 0.5f, 0.5f};

void put(Image &im, int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= im.width || y >= im.height) return;
    float *p = im.at(x, y);
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
}

// A canvas for a map of w x h: at least wide enough for three labels, white band below.
Image canvas(int w, int h) {
    return Image(std::max(w, 3 * textWidth("-0.00e+00") + 4 * kMargin), h + kBand, 3, 1.f);
}

// The bar along the band, coloured by `colour(u)` for u in [0, 1], and labels at both
// ends and the middle.
template <class F>
void colourBar(Image &im, int mapHeight, F colour, const std::string &lo, const std::string &mid,
               const std::string &hi) {
    const int x0 = kMargin, x1 = im.width - kMargin, y0 = mapHeight + 4, y1 = y0 + 10;
    for (int x = x0; x < x1; ++x) {
        const Rgb c = colour(double(x - x0) / double(std::max(1, x1 - x0 - 1)));
        for (int y = y0; y < y1; ++y) put(im, x, y, c);
    }
    const Rgb black = {0, 0, 0};
    const int ty = y1 + 4;
    drawText(im, x0, ty, lo, black);
    drawText(im, (x0 + x1 - textWidth(mid)) / 2, ty, mid, black);
    drawText(im, x1 - textWidth(hi), ty, hi, black);
}

}  // namespace

Rgb viridis(double t) {
    return listed(kViridis, t);
}

Rgb magma(double t) {
    return listed(kMagma, t);
}

Rgb blueWhiteRed(double t) {
    t = std::clamp(std::isfinite(t) ? t : 0.0, -1.0, 1.0);
    const Rgb blue = {0.230f, 0.299f, 0.754f}, red = {0.706f, 0.016f, 0.150f};
    const Rgb &end = t < 0 ? blue : red;
    const float f = float(std::abs(t));
    return {1.f + f * (end[0] - 1.f), 1.f + f * (end[1] - 1.f), 1.f + f * (end[2] - 1.f)};
}

std::string formatScale(double v) {
    char buf[32];
    const double a = std::abs(v);
    if (v == 0)
        std::snprintf(buf, sizeof buf, "0");
    else if (a >= 0.01 && a < 1000)
        std::snprintf(buf, sizeof buf, "%.*f",
                      a >= 100   ? 0
                      : a >= 10  ? 1
                      : a >= 1   ? 2
                      : a >= 0.1 ? 3
                                 : 4,
                      v);
    else
        std::snprintf(buf, sizeof buf, "%.1e", v);
    return buf;
}

int textWidth(const std::string &text, int scale) {
    return int(text.size()) * 4 * scale;
}

void drawText(Image &rgb, int x, int y, const std::string &text, Rgb colour, int scale) {
    for (size_t i = 0; i < text.size(); ++i) {
        const Glyph *g = nullptr;
        for (const Glyph &k : kFont)
            if (k.c == text[i]) g = &k;
        if (!g) continue;
        for (int row = 0; row < 5; ++row)
            for (int col = 0; col < 3; ++col) {
                if (!(g->rows[row] & (4 >> col))) continue;
                for (int sy = 0; sy < scale; ++sy)
                    for (int sx = 0; sx < scale; ++sx)
                        put(rgb, x + int(i) * 4 * scale + col * scale + sx, y + row * scale + sy,
                            colour);
            }
    }
}

Image signedErrorMap(const Image &error, const std::vector<uint8_t> &mask, double scale) {
    if (!(scale > 0)) scale = 1;
    Image im = canvas(error.width, error.height);
    for (int y = 0; y < error.height; ++y)
        for (int x = 0; x < error.width; ++x) {
            const size_t p = size_t(y) * error.width + x;
            const float e = error.pixels[p];
            put(im, x, y, mask[p] && std::isfinite(e) ? blueWhiteRed(e / scale) : kGrey);
        }
    colourBar(
        im, error.height, [](double u) { return blueWhiteRed(2 * u - 1); }, formatScale(-scale),
        "0", formatScale(scale));
    return im;
}

Image magnitudeMap(const Image &magnitude, const std::vector<uint8_t> &mask, double scale,
                   HeatColours colours) {
    if (!(scale > 0)) scale = 1;
    Rgb (*heat)(double) = colours == HeatColours::Magma ? magma : viridis;
    Image im = canvas(magnitude.width, magnitude.height);
    for (int y = 0; y < magnitude.height; ++y)
        for (int x = 0; x < magnitude.width; ++x) {
            const size_t p = size_t(y) * magnitude.width + x;
            const float m = magnitude.pixels[p];
            put(im, x, y, mask[p] && std::isfinite(m) ? heat(m / scale) : kGrey);
        }
    colourBar(
        im, magnitude.height, [heat](double u) { return heat(u); }, "0", formatScale(scale / 2),
        formatScale(scale));
    return im;
}

}  // namespace plumb
