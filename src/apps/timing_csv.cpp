#include "apps/timing_csv.hpp"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <set>
#include <stdexcept>

namespace raycaster::apps {

std::string csv_escape(std::string_view field) {
    if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
    std::string out = "\"";
    for (const char c : field) {
        if (c == '"') out += '"';
        out += c;
    }
    out += '"';
    return out;
}

std::string csv_number(double value) {
    std::array<char, 64> buffer{};
    // snprintf's %g follows the C locale unless the program changed it, which the
    // harness never does.
    std::snprintf(buffer.data(), buffer.size(), "%.9g", value);
    return buffer.data();
}

CsvWriter::CsvWriter(std::ostream& out, std::vector<std::string> columns) : out_(out), columns_(std::move(columns)) {
    if (columns_.empty()) throw std::invalid_argument("CSV: no columns");
    std::set<std::string> seen;
    for (const std::string& c : columns_) {
        if (!seen.insert(c).second) throw std::invalid_argument("CSV: column '" + c + "' appears twice");
    }
}

void CsvWriter::context(std::string_view key, std::string_view value) {
    if (header_written_) throw std::logic_error("CSV: context line '" + std::string(key) + "' after the header");
    if (key.empty() || key.find_first_of(":\r\n") != std::string_view::npos) {
        throw std::invalid_argument("CSV: context key '" + std::string(key) + "' is empty or holds ':' or a line break");
    }
    std::string v(value);
    for (char& c : v) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    out_ << "# " << key << ": " << v << "\n";
}

void CsvWriter::header() {
    if (header_written_) return;
    for (std::size_t i = 0; i < columns_.size(); ++i) out_ << (i ? "," : "") << csv_escape(columns_[i]);
    out_ << "\n";
    header_written_ = true;
}

void CsvWriter::row(const std::vector<std::string>& fields) {
    if (fields.size() != columns_.size()) {
        throw std::invalid_argument("CSV: a row of " + std::to_string(fields.size()) + " fields for " +
                                    std::to_string(columns_.size()) + " columns");
    }
    header();
    for (std::size_t i = 0; i < fields.size(); ++i) out_ << (i ? "," : "") << csv_escape(fields[i]);
    out_ << "\n";
    out_.flush();  // a run cut short keeps every finished row
}

namespace {

std::string trim(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
    std::size_t start = 0;
    while (start < s.size() && (s[start] == ' ' || s[start] == '\t')) ++start;
    return s.substr(start);
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("model name", 0) == 0) {
            const std::size_t colon = line.find(':');
            if (colon != std::string::npos) return trim(line.substr(colon + 1));
        }
    }
    return "unknown";
}

// The first line a shell command prints, or "" when it fails.
std::string first_line_of(const std::string& command) {
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return "";
    std::array<char, 256> buffer{};
    std::string out;
    if (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe)) out = buffer.data();
    while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe)) {
    }
    const int status = pclose(pipe);
    return status == 0 ? trim(out) : "";
}

std::string source_dir_argument() {
#ifdef RAYCASTER_SOURCE_DIR
    std::string dir = RAYCASTER_SOURCE_DIR;
    std::string quoted = "'";
    for (const char c : dir) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return "-C " + quoted + "' ";
#else
    return "";
#endif
}

}  // namespace

RunContext current_context(const std::vector<std::string>& argv) {
    RunContext c;
    c.cpu = cpu_model();
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    c.cores = cores > 0 ? static_cast<int>(cores) : 0;
#ifdef RAYCASTER_COMPILER
    c.compiler = RAYCASTER_COMPILER;
#else
    c.compiler = "unknown";
#endif
#ifdef RAYCASTER_BUILD_TYPE
    c.build_type = RAYCASTER_BUILD_TYPE;
#endif
    if (c.build_type.empty()) c.build_type = "unknown";
    const std::string git = "git " + source_dir_argument();
    c.commit = first_line_of(git + "rev-parse --short HEAD 2>/dev/null");
    if (c.commit.empty()) {
        c.commit = "unknown";
    } else {
        c.dirty = !first_line_of(git + "status --porcelain --untracked-files=no 2>/dev/null").empty();
    }
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    std::array<char, 32> date{};
    std::strftime(date.data(), date.size(), "%Y-%m-%dT%H:%M:%SZ", &utc);
    c.date = date.data();
    for (std::size_t i = 0; i < argv.size(); ++i) c.command += (i ? " " : "") + argv[i];
    std::ifstream loadavg("/proc/loadavg");
    std::string one, five, fifteen;
    if (loadavg >> one >> five >> fifteen) {
        c.load = one + " " + five + " " + fifteen;
    } else {
        c.load = "unknown";
    }
    return c;
}

void write_context(CsvWriter& csv, const RunContext& context) {
    csv.context("cpu", context.cpu);
    csv.context("cores", std::to_string(context.cores));
    csv.context("compiler", context.compiler);
    csv.context("build_type", context.build_type);
    csv.context("commit", context.commit + (context.dirty ? " (with uncommitted changes)" : ""));
    csv.context("date", context.date);
    csv.context("command", context.command);
    csv.context("load", context.load);
}

}  // namespace raycaster::apps
