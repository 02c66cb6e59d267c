// The data an exvis HTML page hands its script (window.EXVIS_DATA, web/page.h), parsed back.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

namespace exvis::testing {

inline nlohmann::json page_data(const std::string& html) {
  const std::string start = "window.EXVIS_DATA = ";
  const size_t a = html.find(start);
  const size_t b = html.find(";\n</script>", a);
  EXPECT_NE(a, std::string::npos);
  EXPECT_NE(b, std::string::npos);
  if (a == std::string::npos || b == std::string::npos) return nullptr;
  return nlohmann::json::parse(html.substr(a + start.size(), b - a - start.size()));
}

}  // namespace exvis::testing
