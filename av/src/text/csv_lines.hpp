#pragma once
// The lines of the small CSV-like files (markers, time maps, batch jobs): records with their
// line numbers, a UTF-8 byte order mark skipped, LF, CRLF or CR line ends, '#' comments and
// blank lines left out, text trimmed; fields split and read as numbers. Each file's own
// grammar (which separators, what a header is) stays with its reader.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace av {
namespace text {

// Where a '#' starts a comment: anywhere in a line (markers, time maps), or only as the
// line's first character (batch jobs, whose options may hold a '#').
enum class Comments { anywhere, whole_line };

struct CsvRecord {
    std::size_t line = 0;   // 1-based
    std::string_view text;  // without its comment, trimmed, never empty
    bool first = false;     // the file's first record (where a header may be)
};

class CsvLines {
public:
    CsvLines(std::string_view text, Comments comments);
    // The next record; false at the end of the text.
    bool next(CsvRecord& record);

private:
    std::string_view text_;
    Comments comments_;
    std::size_t pos_ = 0, line_ = 0;
    bool seen_ = false;
};

// "<name>:<line>: ", how an error in a record starts.
std::string record_where(const std::string& name, const CsvRecord& record);

// The fields of `record` between single separators (any of `separators`), each trimmed;
// "1,,2" has three.
void split_fields(std::string_view record, std::string_view separators,
                  std::vector<std::string_view>& fields);

// The whole of `field` (trimmed) as a finite number, a leading '+' allowed, in the C locale.
bool parse_finite(std::string_view field, double& value);

}  // namespace text
}  // namespace av
