// Text in HTML and SVG (the compare, furnace and diagnose reports): the characters that
// would end a text node or an attribute value, replaced by their entities (HTML Living
// Standard, "Serializing HTML fragments", escaping a string).
#pragma once

#include <string>

namespace plumb {

inline std::string escapeHtml(const std::string &s) {
    std::string o;
    o.reserve(s.size());
    for (char c : s) {
        switch (c) {
            case '&':
                o += "&amp;";
                break;
            case '<':
                o += "&lt;";
                break;
            case '>':
                o += "&gt;";
                break;
            case '"':
                o += "&quot;";
                break;
            default:
                o += c;
        }
    }
    return o;
}

// The start of a report page, through <body>: the look the compare and furnace reports share
// (tables of figures, pass / fail colours, pixelated images), then `css` of its own.
inline std::string reportPageStart(const std::string &title, const std::string &css) {
    return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + escapeHtml(title) +
           "</title>\n<style>\n"
           "body{font-family:sans-serif;margin:16px;color:#222;background:#fff}\n"
           "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;"
           "padding:2px 6px;\nfont-size:13px;text-align:right}th{background:#eee}"
           "td:first-child{text-align:left}\n"
           ".pass{color:#0a0}.fail{color:#c00;font-weight:bold}.na{color:#888}\n"
           ".verdict{font-size:22px}img{image-rendering:pixelated}\n" +
           css + "\n</style></head><body>\n<h1>" + escapeHtml(title) + "</h1>\n";
}

}  // namespace plumb
