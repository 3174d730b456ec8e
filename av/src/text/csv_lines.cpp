#include "text/csv_lines.hpp"

#include "text/text_scan.hpp"

namespace av {
namespace text {

CsvLines::CsvLines(std::string_view text, Comments comments) : text_(skip_bom(text)), comments_(comments) {}

bool CsvLines::next(CsvRecord& record) {
    while (pos_ < text_.size()) {
        std::size_t end = text_.find_first_of("\r\n", pos_);
        if (end == std::string_view::npos) end = text_.size();
        std::string_view line = text_.substr(pos_, end - pos_);
        ++line_;
        pos_ = end;
        consume_line_end(text_, pos_);
        if (comments_ == Comments::anywhere) line = line.substr(0, line.find('#'));
        line = trim(line);
        if (line.empty() || (comments_ == Comments::whole_line && line.front() == '#')) continue;
        record.line = line_;
        record.text = line;
        record.first = !seen_;
        seen_ = true;
        return true;
    }
    return false;
}

std::string record_where(const std::string& name, const CsvRecord& record) {
    return name + ":" + std::to_string(record.line) + ": ";
}

void split_fields(std::string_view record, std::string_view separators,
                  std::vector<std::string_view>& fields) {
    fields.clear();
    for (;;) {
        const std::size_t sep = record.find_first_of(separators);
        fields.push_back(trim(record.substr(0, sep)));
        if (sep == std::string_view::npos) return;
        record.remove_prefix(sep + 1);
    }
}

bool parse_finite(std::string_view field, double& value) {
    return parse_double(trim(field), value) == NumberStatus::ok;
}

}  // namespace text
}  // namespace av
