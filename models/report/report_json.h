// report.json: every number of an evaluation report, so that runs can be compared.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/report/binomial.h"
#include "models/report/report.h"

namespace exvis::report {

// {"successes", "trials", "chance", "p_one_sided" (P(X >= k)), "p_less", "p_two_sided"}.
nlohmann::json binomial_json(const BinomialTest& test);

// leave_one_out's numbers as exvis eval writes them: {"mode", "w1_ratio", "in_range",
// "in_range_neutral", "energy_error", "energy_error_neutral", "mouth_r", "lip_corner_r"} per mode;
// per fold {"held_out", "mode", "components", the same measures, "flipped_components",
// "flipped_by_construction", "per_component": [...]}; and {"expression", "summary", "folds"}.
// The report extends these objects, so both files read alike.
nlohmann::json mode_summary_json(const expression::ModeSummary& summary);
nlohmann::json fold_json(const expression::FoldResult& fold);
nlohmann::json evaluation_json(const expression::Evaluation& evaluation);

// One expression: summary per mode, per-fold metrics (leave_one_out's and this report's), the
// classifiers and the figure data. NaN (no speech points) is written as null.
nlohmann::json expression_report_json(const ExpressionReport& report);

// The whole report: {"corpus", "protocol", "tests", "summary_table", "expressions": [...]}.
nlohmann::json report_json(const std::string& corpus, const std::vector<ExpressionReport>& reports);

}  // namespace exvis::report
