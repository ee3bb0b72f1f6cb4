#include "compare/flip.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "compare/metrics.h"
#include "image/color.h"

namespace plumb {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Planes are float (FLIP stays within 3e-5 of the double-precision Python reference,
// tests/flip_test.cpp); the per-pixel colour arithmetic is double.
using Plane = std::vector<float>;

// ---- colour spaces -------------------------------------------------------------------

// Linear sRGB (Rec.709 primaries, D65) to CIE XYZ: IEC 61966-2-1:1999, section 5.2.
constexpr double kRgbToXyz[3][3] = {{0.4124564, 0.3575761, 0.1804375},
                                    {0.2126729, 0.7151522, 0.0721750},
                                    {0.0193339, 0.1191920, 0.9503041}};

struct ColourSpaces {
    double xyzToRgb[3][3];
    double white[3];  // XYZ of linear RGB (1, 1, 1): the reference white (Xn, Yn, Zn)
};

const ColourSpaces &colourSpaces() {
    static const ColourSpaces cs = [] {
        ColourSpaces s{};
        const auto &m = kRgbToXyz;
        for (int i = 0; i < 3; ++i) s.white[i] = m[i][0] + m[i][1] + m[i][2];
        // The inverse by cofactors.
        const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                const int a = (j + 1) % 3, b = (j + 2) % 3, c = (i + 1) % 3, d = (i + 2) % 3;
                s.xyzToRgb[i][j] = (m[a][c] * m[b][d] - m[a][d] * m[b][c]) / det;
            }
        return s;
    }();
    return cs;
}

void mul(const double m[3][3], const double in[3], double out[3]) {
    for (int i = 0; i < 3; ++i) out[i] = m[i][0] * in[0] + m[i][1] * in[1] + m[i][2] * in[2];
}

// CIELAB's f (CIE 15:2004, 8.2.1): t^(1/3) above (6/29)^3, else the linear segment.
double labF(double t) {
    constexpr double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
}

// Linear RGB in [0, 1] to Hunt-adjusted CIELAB (2020, section 4.1: a_H = 0.01 L a).
void huntLab(const double rgb[3], double out[3]) {
    const ColourSpaces &cs = colourSpaces();
    double xyz[3];
    mul(kRgbToXyz, rgb, xyz);
    const double fx = labF(xyz[0] / cs.white[0]), fy = labF(xyz[1] / cs.white[1]),
                 fz = labF(xyz[2] / cs.white[2]);
    const double L = 116 * fy - 16, a = 500 * (fx - fy), b = 200 * (fy - fz);
    out[0] = L;
    out[1] = 0.01 * L * a;
    out[2] = 0.01 * L * b;
}

// HyAB (Abasi, Amani Tehran, Fairchild 2020): city block in L, Euclidean in (a, b).
double hyab(const double p[3], const double q[3]) {
    const double da = p[1] - q[1], db = p[2] - q[2];
    return std::abs(p[0] - q[0]) + std::sqrt(da * da + db * db);
}

// cmax = HyAB(Hunt(green), Hunt(blue))^qc, the largest colour difference (section 4.1).
double colourMax() {
    static const double c = [] {
        const double green[3] = {0, 1, 0}, blue[3] = {0, 0, 1};
        double g[3], b[3];
        huntLab(green, g);
        huntLab(blue, b);
        return std::pow(hyab(g, b), kFlipQc);
    }();
    return c;
}

// ---- filters -------------------------------------------------------------------------

struct Kernel {
    int radius = 0;
    std::vector<double> w;  // 2 radius + 1 taps, tap i at offset i - radius
    int parity = 1;         // w(-x) = parity w(x): 1 even (Gaussians), -1 odd (dG/dx)
};

// One Gaussian term of a CSF: weight (share of the 2D kernel's sum) and its 1D factor
// normalised to sum 1.
struct CsfTerm {
    double weight;
    Kernel k;
};

struct Filters {
    std::vector<CsfTerm> csf[3];  // Yy, Cx, Cz
    Kernel g, d, dd;              // feature detection: Gaussian, first, second derivative
};

// The CSF filter of one channel (2020, section 4.1 and its table of a1 b1 a2 b2).
std::vector<CsfTerm> csfTerms(double a1, double b1, double a2, double b2, int radius, double ppd) {
    struct Raw {
        double a, b;
    } terms[2] = {{a1, b1}, {a2, b2}};
    std::vector<CsfTerm> out;
    double total = 0;
    for (const Raw &t : terms) {
        if (t.a == 0) continue;
        CsfTerm c{0, {radius, std::vector<double>(2 * radius + 1), 1}};
        double sum = 0;
        for (int i = -radius; i <= radius; ++i) {
            const double r = i / ppd;  // degrees
            sum += c.k.w[i + radius] = std::exp(-kPi * kPi * r * r / t.b);
        }
        for (double &v : c.k.w) v /= sum;
        // The 2D term a sqrt(pi/b) g(x) g(y) sums to a sqrt(pi/b) sum^2.
        c.weight = t.a * std::sqrt(kPi / t.b) * sum * sum;
        total += c.weight;
        out.push_back(std::move(c));
    }
    for (CsfTerm &c : out) c.weight /= total;
    return out;
}

Filters makeFilters(double ppd) {
    Filters f;
    // Section 4.1: one radius for all three channels, from the widest Gaussian.
    const double bMax = 0.04;
    const int r = int(std::ceil(3 * std::sqrt(bMax / (2 * kPi * kPi)) * ppd));
    f.csf[0] = csfTerms(1, 0.0047, 0, 1e-5, r, ppd);
    f.csf[1] = csfTerms(1, 0.0053, 0, 1e-5, r, ppd);
    f.csf[2] = csfTerms(34.1, 0.04, 13.5, 0.025, r, ppd);

    // Section 4.2: sigma = 0.5 w ppd. The 2D filters are products of a 1D derivative and
    // a 1D Gaussian across; normalising the Gaussian to sum 1 and the derivative's
    // positive (negative) taps to sum 1 (-1) gives the 2D filters the paper's
    // normalisation.
    const double sigma = 0.5 * kFlipFeatureWidth * ppd;
    const int rf = int(std::ceil(3 * sigma));
    f.g = f.d = f.dd = {rf, std::vector<double>(2 * rf + 1), 1};
    f.d.parity = -1;
    double gs = 0, dPos = 0, ddPos = 0, ddNeg = 0;
    for (int i = -rf; i <= rf; ++i) {
        const double x = i, g = std::exp(-x * x / (2 * sigma * sigma));
        gs += f.g.w[i + rf] = g;
        const double d = -x / (sigma * sigma) * g;  // dG/dx
        f.d.w[i + rf] = d;
        dPos += d > 0 ? d : 0;
        const double dd = (x * x / (sigma * sigma) - 1) / (sigma * sigma) * g;  // d2G/dx2
        f.dd.w[i + rf] = dd;
        (dd > 0 ? ddPos : ddNeg) += dd;
    }
    for (double &v : f.g.w) v /= gs;
    for (double &v : f.d.w) v /= dPos;
    for (double &v : f.dd.w) v /= v > 0 ? ddPos : -ddNeg;
    return f;
}

// Convolution along x of every row, clamping to the edge (border pixels repeat), with
// up to three kernels of one radius at once (one padded row serves them all) into `out`
// (resized; reused buffers allocate nothing). Even and odd kernels are folded:
// w0 v0 + sum_i w_i (v_i +- v_-i).
void convolveRows(const Plane &in, int w, int h, std::initializer_list<const Kernel *> ks,
                  std::initializer_list<Plane *> out, std::vector<float> &row) {
    const int r = (*ks.begin())->radius;
    row.resize(size_t(w) + 2 * r);
    for (Plane *o : out) o->resize(in.size());
    std::vector<std::vector<float>> taps;  // w_0 .. w_r of each kernel
    for (const Kernel *k : ks) taps.emplace_back(k->w.begin() + r, k->w.end());
    for (int y = 0; y < h; ++y) {
        const float *src = &in[size_t(y) * w];
        for (int x = -r; x < w + r; ++x) row[size_t(x + r)] = src[std::clamp(x, 0, w - 1)];
        const float *c = row.data() + r;
        auto o = out.begin();
        size_t kIndex = 0;
        for (const Kernel *k : ks) {
            const float *t = taps[kIndex++].data();
            float *dst = &(*o++)->at(size_t(y) * w);
            // Tap by tap across the row (vectorises; the row stays in cache).
            const bool even = k->parity > 0;
            for (int x = 0; x < w; ++x) dst[x] = even ? t[0] * c[x] : 0.f;
            for (int i = 1; i <= r; ++i) {
                const float ti = t[i], *right = c + i, *left = c - i;
                if (even)
                    for (int x = 0; x < w; ++x) dst[x] += ti * (right[x] + left[x]);
                else
                    for (int x = 0; x < w; ++x) dst[x] += ti * (right[x] - left[x]);
            }
        }
    }
}

// Convolution along y into `out` (resized), clamping to the edge, folded as convolveRows.
void convolveColumns(const Plane &in, int w, int h, const Kernel &k, Plane &out) {
    out.resize(in.size());
    const int r = k.radius;
    auto rowAt = [&](int y) { return &in[size_t(std::clamp(y, 0, h - 1)) * w]; };
    for (int y = 0; y < h; ++y) {
        float *dst = &out[size_t(y) * w];
        int first = 1;
        if (k.parity > 0) {
            const float *c = rowAt(y), w0 = float(k.w[size_t(r)]);
            for (int x = 0; x < w; ++x) dst[x] = w0 * c[x];
        } else {
            const float *a = rowAt(y + 1), *b = rowAt(y - 1), t = float(k.w[size_t(r + 1)]);
            for (int x = 0; x < w; ++x) dst[x] = t * (a[x] - b[x]);
            first = 2;
        }
        for (int i = first; i <= r; ++i) {
            const float *a = rowAt(y + i), *b = rowAt(y - i), t = float(k.w[size_t(r + i)]);
            if (k.parity > 0)
                for (int x = 0; x < w; ++x) dst[x] += t * (a[x] + b[x]);
            else
                for (int x = 0; x < w; ++x) dst[x] += t * (a[x] - b[x]);
        }
    }
}

// ---- the two pipelines of one image --------------------------------------------------

// What LDR-FLIP needs of one image: its CSF-filtered Hunt-adjusted CIELAB and its edge
// and point feature magnitudes.
struct Prepared {
    Plane lab[3];
    Plane edge, point;
};

// Working planes of prepare(), kept between calls (one per thread).
struct Scratch {
    Plane ycc[3], achromatic, rows, blurred, filtered[3], hg, hd, hdd, a, b;
    std::vector<float> row;
};

double sanitise(float v) {
    return std::isfinite(v) ? std::clamp(double(v), 0.0, 1.0) : 0.0;
}

// HDR-FLIP's exposed, tone-mapped and clamped value of one linear channel value.
float exposedValue(float v, double scale) {
    const double x = std::isfinite(v) ? std::max(double(v), 0.0) : 0.0;
    return float(std::min(1.0, flipToneMap(scale * x)));
}

// `linear` (channels 0-2) as LDR-FLIP's input; with `exposure`, HDR-FLIP's exposed,
// tone-mapped version of it (flipExposed) instead.
void prepare(const Image &linear, const double *exposure, const Filters &f, Scratch &s,
             Prepared &out) {
    const int w = linear.width, h = linear.height;
    const size_t n = size_t(w) * h;
    const ColourSpaces &cs = colourSpaces();
    const double scale = exposure ? std::exp2(*exposure) : 1;

    // Step 1: YyCxCz, and the achromatic channel Y/Yn for the features.
    for (Plane &p : s.ycc) p.resize(n);
    s.achromatic.resize(n);
    for (size_t p = 0; p < n; ++p) {
        const float *c = &linear.pixels[p * linear.channels];
        double rgb[3];
        for (int k = 0; k < 3; ++k) rgb[k] = sanitise(exposure ? exposedValue(c[k], scale) : c[k]);
        double xyz[3];
        mul(kRgbToXyz, rgb, xyz);
        const double x = xyz[0] / cs.white[0], y = xyz[1] / cs.white[1], z = xyz[2] / cs.white[2];
        s.ycc[0][p] = float(116 * y - 16);
        s.ycc[1][p] = float(500 * (x - y));
        s.ycc[2][p] = float(200 * (y - z));
        s.achromatic[p] = float(y);
    }

    // Step 2: the CSF filters, each term separable.
    for (int c = 0; c < 3; ++c) {
        s.filtered[c].assign(n, 0.f);
        for (const CsfTerm &t : f.csf[c]) {
            convolveRows(s.ycc[c], w, h, {&t.k}, {&s.rows}, s.row);
            convolveColumns(s.rows, w, h, t.k, s.blurred);
            const float weight = float(t.weight);
            for (size_t p = 0; p < n; ++p) s.filtered[c][p] += weight * s.blurred[p];
        }
    }

    // Step 3: back to linear RGB clamped to [0, 1], then Hunt-adjusted CIELAB.
    for (Plane &p : out.lab) p.resize(n);
    for (size_t p = 0; p < n; ++p) {
        const double y = (double(s.filtered[0][p]) + 16) / 116;
        const double xyz[3] = {(s.filtered[1][p] / 500.0 + y) * cs.white[0], y * cs.white[1],
                               (y - s.filtered[2][p] / 200.0) * cs.white[2]};
        double rgb[3], lab[3];
        mul(cs.xyzToRgb, xyz, rgb);
        for (double &v : rgb) v = std::clamp(v, 0.0, 1.0);
        huntLab(rgb, lab);
        for (int k = 0; k < 3; ++k) out.lab[k][p] = float(lab[k]);
    }

    // Step 6: edge and point features of the achromatic channel: (I * Gx, I * Gy) and
    // (I * Gxx, I * Gyy), each 2D filter a derivative along one axis times a Gaussian
    // along the other.
    convolveRows(s.achromatic, w, h, {&f.g, &f.d, &f.dd}, {&s.hg, &s.hd, &s.hdd}, s.row);
    out.edge.resize(n);
    out.point.resize(n);
    convolveColumns(s.hd, w, h, f.g, s.a);  // I * Gx
    convolveColumns(s.hg, w, h, f.d, s.b);  // I * Gy
    for (size_t p = 0; p < n; ++p) out.edge[p] = std::sqrt(s.a[p] * s.a[p] + s.b[p] * s.b[p]);
    convolveColumns(s.hdd, w, h, f.g, s.a);  // I * Gxx
    convolveColumns(s.hg, w, h, f.dd, s.b);  // I * Gyy
    for (size_t p = 0; p < n; ++p) out.point[p] = std::sqrt(s.a[p] * s.a[p] + s.b[p] * s.b[p]);
}

// Steps 4, 5, 7 and 8: the per-pixel error of two prepared images.
Image combine(const Prepared &t, const Prepared &r, int w, int h) {
    Image map(w, h, 1);
    const double cmax = colourMax(), knee = kFlipPc * cmax;
    static_assert(kFlipQf == 0.5, "dE_f below takes the square root for ^qf");
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        const double lt[3] = {t.lab[0][p], t.lab[1][p], t.lab[2][p]},
                     lr[3] = {r.lab[0][p], r.lab[1][p], r.lab[2][p]};
        const double e = std::pow(hyab(lt, lr), kFlipQc);
        const double colour =
            e < knee ? kFlipPt / knee * e : kFlipPt + (e - knee) / (cmax - knee) * (1 - kFlipPt);
        const double feature = std::sqrt(std::max(std::abs(double(t.edge[p]) - r.edge[p]),
                                                  std::abs(double(t.point[p]) - r.point[p])) /
                                         std::sqrt(2.0));
        map.pixels[p] = float(std::clamp(std::pow(colour, 1 - feature), 0.0, 1.0));
    }
    return map;
}

// LDR-FLIP of a pair (with `exposure`: of its exposed, tone-mapped images), the two
// images prepared side by side on two threads when `threads`.
struct PairWork {
    Scratch st, sr;
    Prepared t, r;
};

Image flipPair(const Image &test, const Image &reference, const double *exposure, const Filters &f,
               bool threads, PairWork &wk) {
    if (threads) {
        std::thread other([&] { prepare(test, exposure, f, wk.st, wk.t); });
        prepare(reference, exposure, f, wk.sr, wk.r);
        other.join();
    } else {
        prepare(test, exposure, f, wk.st, wk.t);
        prepare(reference, exposure, f, wk.sr, wk.r);
    }
    return combine(wk.t, wk.r, reference.width, reference.height);
}

int cores() {
    return std::max(1, int(std::thread::hardware_concurrency()));
}

}  // namespace

double flipPixelsPerDegree(double distance, double width, double pixels) {
    return distance * (pixels / width) * kPi / 180;
}

double flipDefaultPpd() {
    return flipPixelsPerDegree(0.7, 0.7, 3840);
}

Image flipLdrLinear(const Image &test, const Image &reference, double ppd) {
    PairWork wk;
    return flipPair(test, reference, nullptr, makeFilters(ppd), cores() > 1, wk);
}

Image flipLdrSrgb(const Image &test, const Image &reference, double ppd) {
    auto decode = [](const Image &im) {
        Image out(im.width, im.height, 3);
        for (size_t p = 0; p < size_t(im.width) * im.height; ++p)
            for (int c = 0; c < 3; ++c)
                out.pixels[p * 3 + c] =
                    srgbToLinear(std::clamp(im.pixels[p * im.channels + c], 0.f, 1.f));
        return out;
    };
    return flipLdrLinear(decode(test), decode(reference), ppd);
}

double flipToneMap(double x) {
    constexpr double k0 = 0.6 * 0.6 * 2.51, k1 = 0.6 * 0.03, k2 = 0, k3 = 0.6 * 0.6 * 2.43,
                     k4 = 0.6 * 0.59, k5 = 0.14;
    return (k0 * x * x + k1 * x + k2) / (k3 * x * x + k4 * x + k5);
}

Image flipExposed(const Image &linear, double c) {
    Image out(linear.width, linear.height, 3);
    const double scale = std::exp2(c);
    for (size_t p = 0; p < size_t(linear.width) * linear.height; ++p)
        for (int k = 0; k < 3; ++k)
            out.pixels[p * 3 + k] = exposedValue(linear.pixels[p * linear.channels + k], scale);
    return out;
}

FlipExposures flipExposures(const Image &reference, const std::vector<uint8_t> *valid) {
    // x_p: the positive root of (t k3 - k0) x^2 + (t k4 - k1) x + t k5 - k2 = 0, t =
    // 0.85.
    constexpr double k0 = 0.6 * 0.6 * 2.51, k1 = 0.6 * 0.03, k2 = 0, k3 = 0.6 * 0.6 * 2.43,
                     k4 = 0.6 * 0.59, k5 = 0.14, t = kFlipExposureTarget;
    const double A = t * k3 - k0, B = t * k4 - k1, C = t * k5 - k2;
    const double xp = (-B - std::sqrt(B * B - 4 * A * C)) / (2 * A);  // A < 0 < C

    std::vector<double> y, positive;
    double yMax = 0;
    for (size_t p = 0; p < size_t(reference.width) * reference.height; ++p) {
        if (valid && !(*valid)[p]) continue;
        const float *c = &reference.pixels[p * reference.channels];
        const double l = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        if (!std::isfinite(l)) continue;
        y.push_back(std::max(l, 0.0));
        if (l > 0) positive.push_back(l);
        yMax = std::max(yMax, y.back());
    }
    FlipExposures e;
    if (yMax > 0) {
        double median = percentile(y, 50);
        if (median <= 0) median = percentile(positive, 50);
        e.start = std::log2(xp / yMax);
        e.stop = std::log2(xp / median);
    }
    const int n = std::max(2, int(std::ceil(e.stop - e.start)));
    for (int i = 0; i < n; ++i) e.values.push_back(e.start + i * (e.stop - e.start) / (n - 1));
    return e;
}

HdrFlip flipHdr(const Image &test, const Image &reference, double ppd,
                const std::vector<uint8_t> *valid) {
    const Filters f = makeFilters(ppd);
    HdrFlip out;
    out.exposures = flipExposures(reference, valid);
    const size_t n = out.exposures.values.size();
    // One exposure per task, on as many threads as there are cores.
    std::vector<Image> maps(n);
    std::atomic<size_t> next{0};
    auto work = [&] {
        PairWork wk;
        for (size_t i; (i = next.fetch_add(1)) < n;)
            maps[i] = flipPair(test, reference, &out.exposures.values[i], f, false, wk);
    };
    std::vector<std::thread> threads;
    for (int t = 1; t < std::min(cores(), int(n)); ++t) threads.emplace_back(work);
    work();
    for (std::thread &t : threads) t.join();
    out.map = Image(reference.width, reference.height, 1, 0.f);
    out.exposureMap = Image(reference.width, reference.height, 1, 0.f);
    for (size_t i = 0; i < n; ++i)
        for (size_t p = 0; p < maps[i].pixels.size(); ++p)
            if (i == 0 || maps[i].pixels[p] > out.map.pixels[p]) {
                out.map.pixels[p] = maps[i].pixels[p];
                out.exposureMap.pixels[p] = float(i);
            }
    return out;
}

double meanOver(const Image &map, const std::vector<uint8_t> *mask) {
    double sum = 0;
    size_t n = 0;
    for (size_t p = 0; p < map.pixels.size(); ++p) {
        if (mask && !(*mask)[p]) continue;
        sum += map.pixels[p];
        ++n;
    }
    return n ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace plumb
