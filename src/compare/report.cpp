#include "compare/report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compare/colormap.h"
#include "core/error.h"
#include "core/html.h"
#include "image/preview.h"

namespace plumb {

namespace {

std::string html(const std::string &s) {
    return escapeHtml(s);
}

std::string fmt(double v) {
    if (std::isnan(v)) return "&ndash;";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

const char *verdictClass(Verdict v) {
    return v == Verdict::Pass ? "pass" : v == Verdict::Fail ? "fail" : "na";
}

// The pass/fail cell of a region's row: the verdicts of the thresholds on that region.
std::string verdict(const Comparison &c, const std::string &region) {
    std::string out;
    for (const Threshold &t : c.thresholds) {
        if (t.region != region) continue;
        out += std::string("<span class=\"") + verdictClass(t.verdict) + "\">" +
               html(t.toString()) + ": " + verdictName(t.verdict) + "</span> ";
    }
    return out.empty() ? "&ndash;" : out;
}

void settingsTable(std::ostream &o, const Comparison &c) {
    std::map<std::string, std::pair<std::string, std::string>> rows;
    for (const auto &e : c.testMeta) rows[e.first].first = e.second;
    for (const auto &e : c.referenceMeta) rows[e.first].second = e.second;
    o << "<table><tr><th>plumb/</th><th>test</th><th>reference</th></tr>\n";
    for (const auto &r : rows)
        o << "<tr><td>" << html(r.first) << "</td><td>" << html(r.second.first) << "</td><td>"
          << html(r.second.second) << "</td></tr>\n";
    if (rows.empty()) o << "<tr><td colspan=3>no plumb/* metadata on either side</td></tr>\n";
    o << "</table>\n";
}

}  // namespace

double errorMapScale(const Comparison &c) {
    const std::vector<uint8_t> &valid = c.regions.valid;
    const Image ty = luminance(c.test), ry = luminance(c.reference);
    std::vector<double> e;
    double mx = 0;
    for (size_t p = 0; p < valid.size(); ++p)
        if (valid[p]) {
            e.push_back(std::abs(double(ty.pixels[p]) - ry.pixels[p]));
            mx = std::max(mx, e.back());
        }
    const double p99 = percentile(e, 99);
    return p99 > 0 ? p99 : mx > 0 ? mx : 1.0;
}

void writeReport(const std::string &dir, const Comparison &c) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(dir, "cannot create the report folder: " + ec.message());
    checkWritable(dir + "/index.html");
    const std::vector<uint8_t> &valid = c.regions.valid;

    // Step 1: the images.
    writePreview(dir + "/test.png", c.test);
    writePreview(dir + "/reference.png", c.reference);
    const Image ty = luminance(c.test), ry = luminance(c.reference);
    Image diff(c.width, c.height, 1), mag(c.width, c.height, 1);
    for (size_t p = 0; p < diff.pixels.size(); ++p) {
        diff.pixels[p] = ty.pixels[p] - ry.pixels[p];
        mag.pixels[p] = std::abs(diff.pixels[p]);
    }
    const double scale = errorMapScale(c);
    const Image signedMap = signedErrorMap(diff, valid, scale);
    writeImage8(dir + "/error_signed.png", signedMap);
    writeImage8(dir + "/error_magnitude.png", magnitudeMap(mag, valid, scale));
    // FLIP maps on FLIP's own scale [0, 1], magma as in the FLIP papers.
    writeImage8(dir + "/flip.png", magnitudeMap(c.flip.map, valid, 1.0, HeatColours::Magma));
    writeImage8(dir + "/flip_ldr.png", magnitudeMap(c.flipLdr, valid, 1.0, HeatColours::Magma));
    // Small images are shown enlarged by an integer factor (pixelated), up to ~512 wide.
    const int zoom = std::max(1, 512 / std::max(1, c.width));
    const std::string imgW = " width=\"" + std::to_string(c.width * zoom) + "\"",
                      mapW = " width=\"" +
                             std::to_string(signedMap.width * std::max(1, 512 / signedMap.width)) +
                             "\"";
    const double zScale = 5;
    if (c.hasVariance) {
        // Per pixel, the channel z of largest magnitude.
        Image z(c.width, c.height, 1, std::nanf(""));
        std::vector<uint8_t> tested(valid.size(), 0);
        for (size_t p = 0; p < z.pixels.size(); ++p)
            for (int k = 0; k < 3; ++k) {
                const float v = c.noise.z.pixels[p * 3 + k];
                if (!std::isfinite(v)) continue;
                tested[p] = 1;
                if (!std::isfinite(z.pixels[p]) || std::abs(v) > std::abs(z.pixels[p]))
                    z.pixels[p] = v;
            }
        writeImage8(dir + "/zscore.png", signedErrorMap(z, tested, zScale));
    }

    // Step 2: the page.
    std::ostringstream o;
    o << reportPageStart(
        "plumb compare",
        ".maps img,.pair img{margin:4px}\n"
        ".slider{position:relative;display:inline-block}.slider img{display:block}\n"
        ".slider .top{position:absolute;left:0;top:0;clip-path:inset(0 50% 0 0)}");
    o << "<p class=\"verdict\"><span class=\"" << verdictClass(c.verdict) << "\">"
      << (c.verdict == Verdict::Pass   ? "PASS"
          : c.verdict == Verdict::Fail ? "FAIL"
                                       : "CANNOT JUDGE")
      << "</span></p>\n";
    if (!c.reasons.empty()) {
        o << "<ul class=\"reasons\">";
        for (const std::string &r : c.reasons) o << "<li>" << html(r) << "</li>";
        o << "</ul>\n";
    }
    o << "<p>test: <code>" << html(c.testPath) << "</code><br>reference: <code>"
      << html(c.referencePath) << "</code><br>" << c.width << " x " << c.height
      << " pixels; failed outright (in their regions): test pixels NaN, Inf or negative "
      << c.regions.nanTest + c.regions.negativeTest << ", coverage differing " <<
        [&] {
            size_t n = 0;
            for (uint8_t v : c.regions.coverageFailed) n += v;
            return n;
        }()
      << "; reference non-finite (cannot be judged) " << c.regions.nanReference
      << "; display-clipped test pixels " << c.regions.clippedTest << " (left out where "
      << "the reference is above the clip too: " << c.regions.clippedExcluded
      << "); per-pixel tolerance " << fmt(c.tolerance)
      << (c.defaults ? " (defaults for " +
                           std::string(c.textureFormat == "native" ? "native 8-bit" : "float") +
                           " textures" +
                           (c.environmentOnly ? "; the reference shows no geometry, so every "
                                                "pixel is judged"
                                              : "") +
                           ")"
                     : std::string());
    if (const Mask *bf = c.regions.find("backface"))
        o << "<br>back faces: " << bf->count() << " pixels, "
          << (c.regions.backfacesExcluded
                  ? "reported in <code>backface</code> only and left out of every other "
                    "region and of pass/fail (the program does not read gl_FrontFacing)"
                  : "in their regions as well (the program reads gl_FrontFacing, or does "
                    "not say)");
    o << "</p>\n";
    o << R"HTML(<h2>Images</h2>
<div class="pair"><figure style="display:inline-block"><img src="test.png" alt="test")HTML"
      << imgW << R"HTML(>
<figcaption>test</figcaption></figure><figure style="display:inline-block">
<img src="reference.png" alt="reference")HTML"
      << imgW << R"HTML(><figcaption>reference</figcaption></figure></div>
<h3>Flicker</h3>
<p><button id="flipbtn" onclick="toggle()">show the other</button>
<label><input type="checkbox" id="auto" onchange="autoFlicker()"> flicker every 0.5 s</label>
<span id="which">test</span></p>
<img id="flicker" src="test.png" alt="flicker")HTML"
      << imgW << R"HTML(>
<h3>Slider (left: test, right: reference)</h3>
<div class="slider"><img src="reference.png" alt="reference")HTML"
      << imgW << R"HTML(>
<img class="top" id="slidetop" src="test.png" alt="test")HTML"
      << imgW << R"HTML(></div><br>
<input type="range" id="split" min="0" max="100" value="50" style="width:300px"
oninput="document.getElementById('slidetop').style.clipPath='inset(0 '+(100-this.value)+'% 0 0)'">
<script>
var showing='test',timer=null;
function toggle(){showing=showing=='test'?'reference':'test';
document.getElementById('flicker').src=showing+'.png';
document.getElementById('which').textContent=showing;}
function autoFlicker(){if(timer){clearInterval(timer);timer=null;}
if(document.getElementById('auto').checked)timer=setInterval(toggle,500);}
</script>
<p>Previews through OpenColorIO (view Standard); they never enter a figure.</p>
<h2>Error maps</h2><div class="maps">
<figure style="display:inline-block"><img src="error_signed.png" alt="signed error")HTML"
      << mapW << R"HTML(>
<figcaption>luminance t &minus; r, symmetric scale &plusmn;)HTML"
      << fmt(scale) << R"HTML( (blue: test darker)</figcaption></figure>
<figure style="display:inline-block"><img src="error_magnitude.png" alt="error magnitude")HTML"
      << mapW << R"HTML(>
<figcaption>|t &minus; r| of luminance, viridis, 0 to )HTML"
      << fmt(scale) << "</figcaption></figure>\n";
    if (c.hasVariance)
        o << "<figure style=\"display:inline-block\"><img src=\"zscore.png\" "
             "alt=\"z-score\""
          << mapW
          << ">"
             "<figcaption>z-score (t &minus; r) / sqrt(var), channel of largest |z|, "
             "&plusmn;"
          << fmt(zScale) << "</figcaption></figure>\n";
    o << "<figure style=\"display:inline-block\"><img src=\"flip.png\" alt=\"HDR-FLIP\"" << mapW
      << "><figcaption>HDR-FLIP, magma, 0 to 1 (" << c.flip.exposures.values.size()
      << " exposures, " << fmt(c.flip.exposures.start) << " to " << fmt(c.flip.exposures.stop)
      << " stops)</figcaption></figure>\n"
      << "<figure style=\"display:inline-block\"><img src=\"flip_ldr.png\" "
         "alt=\"LDR-FLIP\""
      << mapW
      << "><figcaption>LDR-FLIP of the clamped sRGB image, magma, 0 to 1</figcaption>"
         "</figure>\n";
    o << "</div><p>Grey: pixels with no value to compare (non-finite on either side, or "
         "clipped on both). Map scale: the "
         "99th "
         "percentile of |&Delta;Y|.</p>\n";

    o << "<h2>Figures of the beauty layer (R, G, B "
         "pooled)</h2>\n<table><tr><th>region</th>"
         "<th>pixels</th><th>MAE</th><th>RMSE</th><th>relMSE</th><th>PSNR dB</th>"
         "<th>SSIM</th><th>FLIP</th><th>LDR-FLIP</th><th>max "
         "|e|</th><th>at</th><th>p50</th><th>p90</th>"
         "<th>p99</th><th>significant</th><th>relL1</th><th>non-finite</th><th>coverage "
         "differs</th><th>failed</th><th>pixel error p99</th><th>thresholds</th></tr>\n";
    for (const RegionFigures &f : c.figures) {
        const ErrorStats &s = f.rgb;
        o << "<tr><td>" << html(f.name) << "</td><td>" << f.pixels << "</td><td>" << fmt(s.mae)
          << "</td><td>" << fmt(s.rmse) << "</td><td>" << fmt(s.relmse) << "</td><td>"
          << fmt(s.psnr) << "</td><td>" << fmt(f.ssim) << "</td><td>" << fmt(f.flip) << "</td><td>"
          << fmt(f.flipLdr) << "</td><td>" << fmt(s.maxAbs) << "</td><td>"
          << (s.maxX >= 0 ? std::to_string(s.maxX) + "," + std::to_string(s.maxY) : "")
          << "</td><td>" << fmt(s.p50) << "</td><td>" << fmt(s.p90) << "</td><td>" << fmt(s.p99)
          << "</td><td>" << fmt(f.significant) << "</td><td>" << fmt(f.rell1) << "</td><td>"
          << f.nonFinite << "</td><td>" << f.coverageFailed << "</td><td>" << f.failedPixels << " ("
          << fmt(f.failed) << ")</td><td>" << fmt(f.pixelErrorP99) << "</td><td>"
          << verdict(c, f.name) << "</td></tr>\n";
    }
    o << "</table>\n<p>relMSE: mean (t &minus; r)&sup2; / (r&sup2; + 0.01). PSNR: peak = "
         "maximum of the reference over the region. SSIM: Wang et al. 2004 on Rec.709 "
         "luminance, 11x11 Gaussian &sigma; 1.5, K1 0.01, K2 0.03, L = "
      << fmt(c.ssim.dynamicRange)
      << " (max &minus; min of the reference luminance). FLIP: mean HDR-FLIP (Andersson et "
         "al. 2021) of the linear beauty, exposures from the reference; LDR-FLIP (Andersson "
         "et al. 2020) of the clamped sRGB image; "
      << fmt(c.flipPpd)
      << " pixels per degree. "
         "Significant: share of pixels rejected by the z-test with Benjamini-Hochberg at "
         "&alpha; = 0.01. relL1: &sum;|t &minus; r| / &sum;|r|. Pixel error: max over R G B "
         "of |t &minus; r| / (r + 0.01); a pixel fails when it exceeds the tolerance, or "
         "is NaN, Inf or negative, or its covered sub-sample count differs.</p>\n";

    o << "<h2>Thresholds</h2><table><tr><th>threshold</th><th>seen</th><th>verdict</th>"
         "<th>why</th></tr>\n";
    for (const Threshold &t : c.thresholds)
        o << "<tr><td>" << html(t.toString()) << "</td><td>" << fmt(t.seen) << "</td><td class=\""
          << verdictClass(t.verdict) << "\">" << verdictName(t.verdict) << "</td><td>"
          << html(t.reason) << "</td></tr>\n";
    o << "</table>\n";

    o << "<h2>Other layers (region <code>all</code>; every region in the JSON)</h2>"
         "<table><tr><th>layer.channel</th>"
         "<th>MAE</th><th>RMSE</th><th>max |e|</th><th>at</th><th>p99</th>"
         "<th>pixels differing</th></tr>\n";
    for (const LayerFigures &l : c.layers)
        for (const auto &ch : l.channels)
            o << "<tr><td>" << html(l.name + "." + ch.first) << "</td><td>" << fmt(ch.second.mae)
              << "</td><td>" << fmt(ch.second.rmse) << "</td><td>" << fmt(ch.second.maxAbs)
              << "</td><td>" << ch.second.maxX << "," << ch.second.maxY << "</td><td>"
              << fmt(ch.second.p99) << "</td><td>" << fmt(l.differShare) << "</td></tr>\n";
    o << "</table>\n<h2>Render settings</h2>\n";
    settingsTable(o, c);
    o << "</body></html>\n";

    const std::string page = o.str();
    writeAtomically(dir + "/index.html", [&](const std::string &tmp) {
        std::ofstream f(tmp, std::ios::binary);
        f << page;
        if (!f) throw InputError(dir + "/index.html", "cannot write");
    });
}

}  // namespace plumb
