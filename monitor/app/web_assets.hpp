#pragma once
// The dashboard's files (monitor/web/), embedded at build time.

#include <cstddef>
#include <vector>

namespace pilcfd::monitor_app {

struct WebAsset {
  const char* url;           // "/", "/dashboard.js", ...
  const char* content_type;
  const unsigned char* data;
  std::size_t size;
};

const std::vector<WebAsset>& web_assets();

}  // namespace pilcfd::monitor_app
