// The evaluation report page: the summary table of every expression and transform mode, and the
// paper's figures drawn with Chart.js inside the page: energy and amplitude bars of each
// independent component (fig. 1), IC trajectories of neutral / real expressive / transformed
// (fig. 2), and front views of real expressive, transformed and neutral frames side by side
// (fig. 3, 2-D landmark or vertex scatter).
//
// Example:
//   nlohmann::json j = report::report_json("configs/ravdess_actor01.yaml", reports);
//   Status s = web::write_report_page("out/index.html", "RAVDESS actor 01", j);
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "base/status.h"

namespace exvis::web {

// `report_json` is report.json (models/report/report_json.h), taken as the caller built it so
// that a large report is not written out and parsed back. Written atomically; fails when it is
// not such a report or the Chart.js asset is not installed.
Status write_report_page(const std::filesystem::path& file, const std::string& title,
                         const nlohmann::json& report_json);

}  // namespace exvis::web
