#pragma once
// A report struct (tools/reports.hpp) as the JSON text a command writes or prints.
#include <string>

#include <nlohmann/json.hpp>

#include "av/text_file.hpp"
#include "json_optional.hpp"

namespace tfwarp {

// Removes the null members of every object in `j` (the empty std::optional fields), in place.
void drop_null_members(nlohmann::json& j);

// `report` as pretty-printed JSON (2 spaces) with a final newline, empty optionals left out.
template <class Report>
std::string report_json(const Report& report) {
    nlohmann::json j = report;
    drop_null_members(j);
    return j.dump(2) + "\n";
}

// report_json written atomically to `path`; throws av::Error "<path>: ..." when it cannot be.
template <class Report>
void write_report(const std::string& path, const Report& report) {
    av::write_text_file(path, report_json(report));
}

}  // namespace tfwarp
