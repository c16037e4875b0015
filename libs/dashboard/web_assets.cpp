#include "dashboard/web_assets.hpp"

namespace eco::dashboard {

const WebAsset* find_web_asset(std::string_view path) {
  for (const WebAsset& a : web_assets()) {
    if (a.path == path) return &a;
  }
  return nullptr;
}

std::string_view content_type_of(std::string_view path) {
  const auto ends = [&](std::string_view ext) { return path.ends_with(ext); };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends("LICENSE") || ends(".txt")) return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace eco::dashboard
