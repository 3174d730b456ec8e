#include "av/jobs_csv.hpp"

#include "av/error.hpp"
#include "av/text_file.hpp"
#include "text/csv_lines.hpp"
#include "text/text_scan.hpp"

namespace av {

namespace {

// Splits one CSV line into fields; returns false on an unterminated quote.
bool split_csv_line(std::string_view line, std::vector<std::string>& fields) {
    fields.assign(1, std::string());
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                fields.back() += '"';
                ++i;
            } else if (c == '"')
                quoted = false;
            else
                fields.back() += c;
        } else if (c == '"' && fields.back().find_first_not_of(" \t") == std::string::npos) {
            // A quote opens a quoted field only at its start; inside an unquoted field (the
            // options) quotes are kept for the word splitter.
            fields.back().clear();
            quoted = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else {
            fields.back() += c;
        }
    }
    return !quoted;
}

// Shell-like words: white space separates, "double quotes" group.
bool split_words(const std::string& text, std::vector<std::string>& words) {
    std::string word;
    bool quoted = false, have = false;
    for (char c : text) {
        if (c == '"') {
            quoted = !quoted;
            have = true;
            continue;
        }
        if (!quoted && (c == ' ' || c == '\t')) {
            if (have) words.push_back(word);
            word.clear();
            have = false;
            continue;
        }
        word += c;
        have = true;
    }
    if (have) words.push_back(word);
    return !quoted;
}

}  // namespace

std::vector<JobLine> parse_jobs_csv(std::string_view text, const std::string& name) {
    std::vector<JobLine> jobs;
    std::vector<std::string> fields;
    text::CsvLines lines(text, text::Comments::whole_line);
    for (text::CsvRecord r; lines.next(r);) {
        const std::string where = text::record_where(name, r);
        if (!split_csv_line(r.text, fields)) throw Error(where + "unterminated quote");
        for (std::string& f : fields) f = std::string(text::trim(f));
        if (fields[0] == "command" && jobs.empty()) continue;  // the header
        if (fields.size() < 2 || fields[0].empty() || fields[1].empty())
            throw Error(where + "a job needs at least a command and an input");
        if (fields.size() > 4) throw Error(where + "more than four fields (quote the options?)");
        JobLine job;
        job.line = r.line;
        job.args = {fields[0], fields[1]};
        if (fields.size() > 2 && !fields[2].empty()) job.args.push_back(fields[2]);
        if (fields.size() > 3 && !split_words(fields[3], job.args))
            throw Error(where + "unterminated quote in the options");
        jobs.push_back(std::move(job));
    }
    return jobs;
}

std::vector<JobLine> read_jobs_csv(const std::string& path) {
    return parse_jobs_csv(read_text_file(path), path);
}

}  // namespace av
