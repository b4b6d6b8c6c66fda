// The harness's CSV conventions: "# key: value" context lines first, then one
// header line, then one line per measured run. Fields are quoted (RFC 4180) when
// they hold a comma, a quote or a line break.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace raycaster::apps {

// Quotes `field` when it needs it, doubling any quote inside.
std::string csv_escape(std::string_view field);

// Formats a double with 9 significant digits, the shortest form that keeps a
// float's value, in the C locale ("0.000125", "1e+05").
std::string csv_number(double value);

class CsvWriter {
public:
    // Writes to `out`, which must outlive the writer. Throws
    // std::invalid_argument when `columns` is empty or holds a repeated name.
    CsvWriter(std::ostream& out, std::vector<std::string> columns);

    // A "# key: value" line; only before the header. Line breaks in value become
    // spaces. Throws std::logic_error after the header, std::invalid_argument when
    // the key is empty or holds ':' or a line break.
    void context(std::string_view key, std::string_view value);

    // Writes the header (once; called by the first row() if not before).
    void header();

    // One row. Throws std::invalid_argument naming both counts when the number of
    // fields is not the number of columns.
    void row(const std::vector<std::string>& fields);

    const std::vector<std::string>& columns() const { return columns_; }

private:
    std::ostream& out_;
    std::vector<std::string> columns_;
    bool header_written_ = false;
};

// The context of a measurement, written once per file.
struct RunContext {
    std::string cpu;         // CPU model name
    int cores = 0;           // online cores
    std::string compiler;    // id and version, from CMake
    std::string build_type;  // from CMake
    std::string commit;      // `git rev-parse --short HEAD`, "unknown" without git
    bool dirty = false;      // uncommitted changes to tracked files when measured
    std::string date;        // UTC, ISO 8601
    std::string command;     // the command line
    std::string load;        // 1, 5 and 15-minute load averages at the start ("unknown" without /proc)
};

// Reads this machine's context. Never throws: what cannot be read is "unknown".
RunContext current_context(const std::vector<std::string>& argv);

// Writes the context lines (cpu, cores, compiler, build_type, commit, date,
// command, load). The load average tells a reader whether the machine was shared
// with other work while it was measured.
void write_context(CsvWriter& csv, const RunContext& context);

}  // namespace raycaster::apps
