// The JSON of what a null source's rejection rate means (doe/null_source_checks.h), one form for
// `vodoe power` and `vodoe plan`: {"flagged","cause","calibration":{"analysed","rejected","rate",
// "low","high"},"artefact":{"df","contrast","true_contrast","se","z","p"},"explanation"}, or null
// for a source that is not null in the truth.
#pragma once

#include <nlohmann/json.hpp>

#include "doe/null_source_checks.h"

namespace vodoe::cli {

nlohmann::ordered_json NullCheckJson(const doe::NullSourceCheck& check);

// The CSV columns of NullCheckHeader, comma-separated with a leading comma (empty fields when
// the check was not computed).
const char* NullCheckCsvHeader();  // ",null_flagged,null_cause,calibration,…"
std::string NullCheckCsv(const doe::NullSourceCheck& check);

}  // namespace vodoe::cli
