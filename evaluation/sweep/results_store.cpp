#include "evaluation/sweep/results_store.hpp"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <sqlite3.h>

namespace rgbdlab::eval {
namespace {

constexpr const char* kStatusColumns[] = {"status", "message", "wall_s"};
// the metrics.json fields of INTERFACE.md, so a table of failed runs still has its columns
constexpr const char* kInterfaceMetrics[] = {"ate_rmse_m",
                                             "ate_mean_m",
                                             "ate_median_m",
                                             "ate_std_m",
                                             "ate_min_m",
                                             "ate_max_m",
                                             "ate_pairs",
                                             "ate_alignment",
                                             "rpe_delta",
                                             "rpe_unit",
                                             "rpe_trans_rmse_m",
                                             "rpe_rot_rmse_deg",
                                             "rpe_pairs",
                                             "map_tau_m",
                                             "map_accuracy_mean_m",
                                             "map_accuracy_median_m",
                                             "map_precision",
                                             "map_recall",
                                             "map_fscore",
                                             "map_points",
                                             "integrity",
                                             "decisions_frames",
                                             "decisions_accepted_pct",
                                             "decisions_rejected_pct",
                                             "decisions_forced_pct",
                                             "decisions_skipped_pct",
                                             "decisions_dropped_pct",
                                             "timing_frame_ms_mean",
                                             "timing_frame_ms_std",
                                             "timing_frame_ms_p95",
                                             "timing_frame_ms_max",
                                             "timing_realtime_factor"};

std::string Quote(const std::string& name) {
  std::string out = "\"";
  for (char c : name) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void Flatten(const nlohmann::json& j,
             const std::string& prefix,
             std::vector<std::pair<std::string, CellValue>>* out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      Flatten(it.value(), prefix.empty() ? it.key() : prefix + "_" + it.key(), out);
    }
    return;
  }
  CellValue v;
  if (j.is_null()) {
    v = std::monostate{};
  } else if (j.is_boolean()) {
    v = static_cast<long long>(j.get<bool>() ? 1 : 0);
  } else if (j.is_number_integer()) {
    v = j.get<long long>();
  } else if (j.is_number()) {
    v = j.get<double>();
  } else if (j.is_string()) {
    v = j.get<std::string>();
  } else {
    v = j.dump();
  }
  out->emplace_back(prefix, std::move(v));
}

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& where) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      throw std::runtime_error(where + ": " + sqlite3_errmsg(db) + " in: " + sql);
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int i, const CellValue& v) {
    if (std::holds_alternative<std::monostate>(v)) {
      sqlite3_bind_null(stmt_, i);
    } else if (const auto* n = std::get_if<long long>(&v)) {
      sqlite3_bind_int64(stmt_, i, *n);
    } else if (const auto* d = std::get_if<double>(&v)) {
      sqlite3_bind_double(stmt_, i, *d);
    } else {
      const auto& s = std::get<std::string>(v);
      sqlite3_bind_text(stmt_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
    }
  }
  sqlite3_stmt* get() const { return stmt_; }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

CellValue ColumnValue(sqlite3_stmt* stmt, int i) {
  switch (sqlite3_column_type(stmt, i)) {
    case SQLITE_INTEGER:
      return static_cast<long long>(sqlite3_column_int64(stmt, i));
    case SQLITE_FLOAT:
      return sqlite3_column_double(stmt, i);
    case SQLITE_NULL:
      return std::monostate{};
    default:
      return std::string(reinterpret_cast<const char*>(sqlite3_column_text(stmt, i)));
  }
}

std::string CsvField(const CellValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "";
  if (const auto* n = std::get_if<long long>(&v)) return std::to_string(*n);
  if (const auto* d = std::get_if<double>(&v)) {
    // the shortest text that reads back as the same double
    char text[40];
    for (int digits = 15; digits <= 17; ++digits) {
      std::snprintf(text, sizeof(text), "%.*g", digits, *d);
      if (std::strtod(text, nullptr) == *d) break;
    }
    return text;
  }
  const auto& s = std::get<std::string>(v);
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// run_id -> status of every row of the runs table
std::map<std::string, std::string> ReadRuns(sqlite3* db, const std::string& path) {
  Statement stmt(db, "SELECT run_id, status FROM runs", path);
  std::map<std::string, std::string> runs;
  while (sqlite3_step(stmt.get()) == SQLITE_ROW) {
    const auto* status = sqlite3_column_text(stmt.get(), 1);
    runs[reinterpret_cast<const char*>(sqlite3_column_text(stmt.get(), 0))] =
        status != nullptr ? reinterpret_cast<const char*>(status) : "";
  }
  return runs;
}

}  // namespace

std::vector<std::pair<std::string, CellValue>> FlattenMetrics(const nlohmann::json& metrics) {
  std::vector<std::pair<std::string, CellValue>> out;
  Flatten(metrics, "", &out);
  return out;
}

CellValue ParseCell(const std::string& text) {
  if (text.empty()) return text;
  errno = 0;
  char* end = nullptr;
  const long long n = std::strtoll(text.c_str(), &end, 10);
  if (errno == 0 && *end == '\0') return n;
  errno = 0;
  const double d = std::strtod(text.c_str(), &end);
  if (errno == 0 && *end == '\0') return d;
  return text;
}

ResultsStore::ResultsStore(const std::string& path, const std::vector<std::string>& param_keys)
    : path_(path) {
  if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
    const std::string error = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(path + ": cannot open the results database: " + error);
  }
  sqlite3_busy_timeout(db_, 10000);
  // one transaction for the schema: a killed process leaves the old schema or the whole new one
  try {
    CreateSchema(param_keys);
  } catch (...) {
    sqlite3_close(db_);
    throw;
  }
}

void ResultsStore::CreateSchema(const std::vector<std::string>& param_keys) {
  Exec("BEGIN IMMEDIATE");
  Exec("CREATE TABLE IF NOT EXISTS sweep (key TEXT PRIMARY KEY, value TEXT)");
  Exec(
      "CREATE TABLE IF NOT EXISTS runs (run_id TEXT PRIMARY KEY, run_index INTEGER, scenario TEXT, "
      "pipeline TEXT, seed INTEGER)");
  columns_ = Columns();
  for (const auto& key : param_keys) EnsureColumn(key);
  for (const char* c : kStatusColumns) EnsureColumn(c);
  for (const char* c : kInterfaceMetrics) EnsureColumn(c);
  Exec("COMMIT");
}

ResultsStore::~ResultsStore() {
  sqlite3_close(db_);
}

void ResultsStore::Exec(const std::string& sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error != nullptr ? error : "unknown error";
    sqlite3_free(error);
    throw std::runtime_error(path_ + ": " + message + " in: " + sql);
  }
}

void ResultsStore::EnsureColumn(const std::string& name) {
  for (const auto& c : columns_) {
    if (c == name) return;
  }
  Exec("ALTER TABLE runs ADD COLUMN " + Quote(name));
  columns_.push_back(name);
}

std::vector<std::string> ResultsStore::Columns() const {
  Statement stmt(db_, "PRAGMA table_info(runs)", path_);
  std::vector<std::string> names;
  while (sqlite3_step(stmt.get()) == SQLITE_ROW) {
    names.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(stmt.get(), 1)));
  }
  return names;
}

std::map<std::string, std::string> ResultsStore::RecordedRuns() const {
  return ReadRuns(db_, path_);
}

std::map<std::string, std::string> ResultsStore::ReadRecordedRuns(const std::string& path) {
  if (!std::filesystem::exists(path)) return {};
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string error = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw std::runtime_error(path + ": cannot open the results database: " + error);
  }
  sqlite3_busy_timeout(db, 10000);
  try {
    Statement table(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'runs'", path);
    const int step = sqlite3_step(table.get());
    if (step != SQLITE_ROW && step != SQLITE_DONE) {
      throw std::runtime_error(path + ": cannot read the results database: " + sqlite3_errmsg(db));
    }
    auto runs = step == SQLITE_ROW ? ReadRuns(db, path) : std::map<std::string, std::string>{};
    sqlite3_close(db);
    return runs;
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
}

void ResultsStore::Record(const RunRecord& record) {
  // the cells of the row; a metrics field named like a fixed column gets a "metrics_" prefix
  std::vector<std::pair<std::string, CellValue>> cells = {
      {"run_id", record.run_id},
      {"run_index", static_cast<long long>(record.run_index)},
      {"scenario", record.scenario},
      {"pipeline", record.pipeline},
      {"seed", record.seed ? CellValue(*record.seed) : CellValue(std::monostate{})},
  };
  for (const auto& [key, value] : record.params) cells.emplace_back(key, ParseCell(value));
  cells.emplace_back("status", record.status);
  cells.emplace_back("message", record.message);
  cells.emplace_back("wall_s", record.wall_s);
  const size_t fixed_count = cells.size();
  for (const auto& [key, value] : record.metrics) {
    std::string name = key;
    for (size_t i = 0; i < fixed_count; ++i) {
      if (cells[i].first == name) name = "metrics_" + key;
    }
    cells.emplace_back(name, value);
  }

  Exec("BEGIN IMMEDIATE");
  try {
    for (const auto& cell : cells) EnsureColumn(cell.first);
    std::string sql = "INSERT OR REPLACE INTO runs (";
    std::string marks;
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) sql += ", ";
      sql += Quote(cells[i].first);
      marks += i ? ", ?" : "?";
    }
    sql += ") VALUES (" + marks + ")";
    Statement stmt(db_, sql, path_);
    for (size_t i = 0; i < cells.size(); ++i) stmt.Bind(static_cast<int>(i + 1), cells[i].second);
    if (sqlite3_step(stmt.get()) != SQLITE_DONE) {
      throw std::runtime_error(path_ + ": cannot record run " + record.run_id + ": " +
                               sqlite3_errmsg(db_));
    }
    Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    columns_ = Columns();  // the rollback undid any column added in the transaction
    throw;
  }
}

void ResultsStore::Remove(const std::vector<std::string>& run_ids) {
  Exec("BEGIN IMMEDIATE");
  for (const auto& id : run_ids) {
    Statement stmt(db_, "DELETE FROM runs WHERE run_id = ?", path_);
    stmt.Bind(1, id);
    sqlite3_step(stmt.get());
  }
  Exec("COMMIT");
}

void ResultsStore::SetMeta(const std::string& key, const std::string& value) {
  Statement stmt(db_, "INSERT OR REPLACE INTO sweep (key, value) VALUES (?, ?)", path_);
  stmt.Bind(1, key);
  stmt.Bind(2, value);
  if (sqlite3_step(stmt.get()) != SQLITE_DONE) {
    throw std::runtime_error(path_ + ": cannot write sweep." + key + ": " + sqlite3_errmsg(db_));
  }
}

std::vector<std::vector<CellValue>> ResultsStore::Rows() const {
  Statement stmt(db_, "SELECT * FROM runs ORDER BY run_index, run_id", path_);
  std::vector<std::vector<CellValue>> rows;
  const int n = sqlite3_column_count(stmt.get());
  while (sqlite3_step(stmt.get()) == SQLITE_ROW) {
    std::vector<CellValue> row;
    for (int i = 0; i < n; ++i) row.push_back(ColumnValue(stmt.get(), i));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string ResultsStore::ToCsv() const {
  std::string csv;
  const auto columns = Columns();
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) csv += ',';
    csv += CsvField(columns[i]);
  }
  csv += "\n";
  for (const auto& row : Rows()) {
    for (size_t i = 0; i < row.size(); ++i) {
      if (i > 0) csv += ',';
      csv += CsvField(row[i]);
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace rgbdlab::eval
