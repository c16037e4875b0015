#pragma once
// The dashboard page (services/emission_monitor/web: HTML, JS, CSS and the vendored uPlot),
// compiled into the monitor at build time (embed_web_assets.cmake), so the program serves
// exactly the page it was built with and needs no folder at run time.
#include <span>
#include <string_view>

namespace eco::dashboard {

struct WebAsset {
  std::string_view path;  // as requested: "/index.html", "/vendor/uplot/uPlot.iife.min.js"
  std::string_view body;
};

// Generated: every file of the web folder.
std::span<const WebAsset> web_assets();

const WebAsset* find_web_asset(std::string_view path);
// From the extension; application/octet-stream for one the page does not use.
std::string_view content_type_of(std::string_view path);

}  // namespace eco::dashboard
