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

// One expression: summary per mode, per-fold metrics (leave_one_out's and this report's), the
// classifiers and the figure data. NaN (no speech points) is written as null.
nlohmann::json expression_report_json(const ExpressionReport& report);

// The whole report: {"corpus", "protocol", "tests", "summary_table", "expressions": [...]}.
nlohmann::json report_json(const std::string& corpus, const std::vector<ExpressionReport>& reports);

}  // namespace exvis::report
