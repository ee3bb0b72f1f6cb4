#include "furnace/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/html.h"

namespace plumb::furnace {

namespace {

std::string esc(const std::string &s) {
    return escapeHtml(s);
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
}

std::string tickLabel(double v, double step) {
    const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < 1e-12 ? 0.0 : v);
    return buf;
}

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target) {
    std::vector<double> ticks;
    if (!(hi > lo)) return {lo};
    const double raw = (hi - lo) / std::max(1, target);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
        ticks.push_back(t);
    return ticks;
}

std::string Plot::svg(int width, int height) const {
    // Layout: plot area on the left, legend to its right.
    const double left = 62, top = 34, legendW = 215;
    const double right = width - legendW - 12, bottom = height - 50;
    auto X = [&](double x) { return left + (x - xMin) / (xMax - xMin) * (right - left); };
    auto Y = [&](double y) {
        const double c = std::clamp(y, yMin - 0.05 * (yMax - yMin), yMax + 0.05 * (yMax - yMin));
        return bottom - (c - yMin) / (yMax - yMin) * (bottom - top);
    };
    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    o << "<rect x=\"0\" y=\"0\" width=\"" << width << "\" height=\"" << height
      << "\" fill=\"white\"/>\n";
    o << "<text x=\"" << num(left) << "\" y=\"20\" font-size=\"14\" font-weight=\"bold\">"
      << esc(title) << "</text>\n";
    o << "<clipPath id=\"area\"><rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\""
      << num(right - left) << "\" height=\"" << num(bottom - top) << "\"/></clipPath>\n";
    // Grey x ranges.
    for (const auto &g : greyX) {
        const double x0 = X(std::max(g.first, xMin)), x1 = X(std::min(g.second, xMax));
        o << "<rect x=\"" << num(x0) << "\" y=\"" << num(top) << "\" width=\"" << num(x1 - x0)
          << "\" height=\"" << num(bottom - top) << "\" fill=\"#eeeeee\"/>\n";
        if (!greyLabel.empty())
            o << "<text x=\"" << num(0.5 * (x0 + x1)) << "\" y=\"" << num(bottom - 6)
              << "\" font-size=\"10\" fill=\"#777\" text-anchor=\"middle\">" << esc(greyLabel)
              << "</text>\n";
    }
    // Grid and ticks.
    const std::vector<double> xt = niceTicks(xMin, xMax, 10), yt = niceTicks(yMin, yMax, 6);
    const double xStep = xt.size() > 1 ? xt[1] - xt[0] : 1,
                 yStep = yt.size() > 1 ? yt[1] - yt[0] : 1;
    for (double t : xt) {
        o << "<line x1=\"" << num(X(t)) << "\" y1=\"" << num(top) << "\" x2=\"" << num(X(t))
          << "\" y2=\"" << num(bottom) << "\" stroke=\"#e4e4e4\"/>\n";
        o << "<line x1=\"" << num(X(t)) << "\" y1=\"" << num(bottom) << "\" x2=\"" << num(X(t))
          << "\" y2=\"" << num(bottom + 5) << "\" stroke=\"#333\"/>\n";
        o << "<text x=\"" << num(X(t)) << "\" y=\"" << num(bottom + 18)
          << "\" text-anchor=\"middle\">" << tickLabel(t, xStep) << "</text>\n";
    }
    for (double t : yt) {
        o << "<line x1=\"" << num(left) << "\" y1=\"" << num(Y(t)) << "\" x2=\"" << num(right)
          << "\" y2=\"" << num(Y(t)) << "\" stroke=\"#e4e4e4\"/>\n";
        o << "<line x1=\"" << num(left - 5) << "\" y1=\"" << num(Y(t)) << "\" x2=\"" << num(left)
          << "\" y2=\"" << num(Y(t)) << "\" stroke=\"#333\"/>\n";
        o << "<text x=\"" << num(left - 8) << "\" y=\"" << num(Y(t) + 4)
          << "\" text-anchor=\"end\">" << tickLabel(t, yStep) << "</text>\n";
    }
    // Series, clipped to the plot area.
    o << "<g clip-path=\"url(#area)\">\n";
    for (const PlotSeries &s : series) {
        switch (s.kind) {
            case PlotSeries::Kind::Band: {
                if (s.x.empty()) break;
                o << "<polygon fill=\"" << s.color
                  << "\" fill-opacity=\"0.35\" stroke=\"none\" points=\"";
                for (size_t i = 0; i < s.x.size(); ++i)
                    o << num(X(s.x[i])) << "," << num(Y(s.yHigh[i])) << " ";
                for (size_t i = s.x.size(); i-- > 0;)
                    o << num(X(s.x[i])) << "," << num(Y(s.yLow[i])) << " ";
                o << "\"/>\n";
                break;
            }
            case PlotSeries::Kind::Line:
            case PlotSeries::Kind::Dashed: {
                o << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"2\""
                  << (s.kind == PlotSeries::Kind::Dashed ? " stroke-dasharray=\"6,4\"" : "")
                  << " points=\"";
                for (size_t i = 0; i < s.x.size(); ++i)
                    if (std::isfinite(s.y[i])) o << num(X(s.x[i])) << "," << num(Y(s.y[i])) << " ";
                o << "\"/>\n";
                break;
            }
            case PlotSeries::Kind::Markers: {
                for (size_t i = 0; i < s.x.size(); ++i) {
                    if (!std::isfinite(s.y[i])) continue;
                    if (i < s.yLow.size() && i < s.yHigh.size())
                        o << "<line x1=\"" << num(X(s.x[i])) << "\" y1=\"" << num(Y(s.yLow[i]))
                          << "\" x2=\"" << num(X(s.x[i])) << "\" y2=\"" << num(Y(s.yHigh[i]))
                          << "\" stroke=\"" << s.color << "\"/>\n";
                    o << "<circle cx=\"" << num(X(s.x[i])) << "\" cy=\"" << num(Y(s.y[i]))
                      << "\" r=\"3\" fill=\"" << s.color << "\"/>\n";
                }
                break;
            }
        }
    }
    o << "</g>\n";
    // Axes and labels.
    o << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(right - left)
      << "\" height=\"" << num(bottom - top) << "\" fill=\"none\" stroke=\"#333\"/>\n";
    o << "<text x=\"" << num(0.5 * (left + right)) << "\" y=\"" << num(height - 12)
      << "\" text-anchor=\"middle\">" << esc(xLabel) << "</text>\n";
    o << "<text x=\"16\" y=\"" << num(0.5 * (top + bottom)) << "\" text-anchor=\"middle\" "
      << "transform=\"rotate(-90 16 " << num(0.5 * (top + bottom)) << ")\">" << esc(yLabel)
      << "</text>\n";
    // Legend.
    double ly = top + 6;
    const double lx = right + 16;
    for (const PlotSeries &s : series) {
        if (s.label.empty()) continue;
        switch (s.kind) {
            case PlotSeries::Kind::Band:
                o << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly - 6) << "\" width=\"24\" "
                  << "height=\"12\" fill=\"" << s.color << "\" fill-opacity=\"0.35\"/>\n";
                break;
            case PlotSeries::Kind::Markers:
                o << "<circle cx=\"" << num(lx + 12) << "\" cy=\"" << num(ly)
                  << "\" r=\"3\" fill=\"" << s.color << "\"/>\n";
                break;
            default:
                o << "<line x1=\"" << num(lx) << "\" y1=\"" << num(ly) << "\" x2=\"" << num(lx + 24)
                  << "\" y2=\"" << num(ly) << "\" stroke=\"" << s.color << "\" stroke-width=\"2\""
                  << (s.kind == PlotSeries::Kind::Dashed ? " stroke-dasharray=\"6,4\"" : "")
                  << "/>\n";
        }
        // Long labels wrap at about 24 characters.
        std::istringstream words(s.label);
        std::string word, line;
        std::vector<std::string> lines;
        while (words >> word) {
            if (!line.empty() && line.size() + word.size() > 24) {
                lines.push_back(line);
                line.clear();
            }
            line += (line.empty() ? "" : " ") + word;
        }
        if (!line.empty()) lines.push_back(line);
        for (size_t i = 0; i < lines.size(); ++i)
            o << "<text x=\"" << num(lx + 30) << "\" y=\"" << num(ly + 4 + 14 * i) << "\">"
              << esc(lines[i]) << "</text>\n";
        ly += 14 * std::max<size_t>(1, lines.size()) + 8;
    }
    o << "</svg>\n";
    return o.str();
}

}  // namespace plumb::furnace
