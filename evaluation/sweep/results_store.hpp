#pragma once

/// The results table of a sweep: SQLite `results.sqlite`, table `runs`, one row per finished run,
/// failures included, and `results.csv` with the same columns.
///
/// Columns, in order: run_id, run_index, scenario, pipeline, seed, one column per matrix key (named
/// by the dotted key as written in the sweep file), status (ok | failed | timeout), message,
/// wall_s, then every metrics.json field flattened with '_' (`ate.rmse_m` -> ate_rmse_m,
/// `timing.frame_ms_mean` -> timing_frame_ms_mean). A metrics value that is null stays NULL.
/// Table `sweep` (key, value) holds the study's name, source file and matrix keys.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

struct sqlite3;

namespace rgbdlab::eval {

/// A cell: NULL, integer, real or text.
using CellValue = std::variant<std::monostate, long long, double, std::string>;

/// The metrics.json fields, flattened in document order: nested keys joined with '_', null as
/// monostate, booleans as 0/1, arrays as their JSON text.
std::vector<std::pair<std::string, CellValue>> FlattenMetrics(const nlohmann::json& metrics);

/// A parameter value as a cell: an integer or a real when the whole text is one, else the text.
CellValue ParseCell(const std::string& text);

/// The run statuses of the `status` column.
inline constexpr const char* kStatusOk = "ok";
inline constexpr const char* kStatusFailed = "failed";
inline constexpr const char* kStatusTimeout = "timeout";

/// One row of the runs table.
struct RunRecord {
  std::string run_id;
  int run_index = 0;
  std::string scenario;
  std::string pipeline;
  std::optional<long long> seed;
  std::vector<std::pair<std::string, std::string>> params;  ///< (matrix key, value text).
  std::string status = kStatusOk;
  std::string message;
  double wall_s = 0.0;
  std::vector<std::pair<std::string, CellValue>> metrics;  ///< FlattenMetrics() output.
};

/// The SQLite results database of one sweep folder. Every write is one transaction.
class ResultsStore {
 public:
  /// Opens or creates the database and the runs table with the given matrix columns (added if an
  /// older table lacks them). @throws std::exception naming the path on SQLite errors.
  ResultsStore(const std::string& path, const std::vector<std::string>& param_keys);
  ~ResultsStore();
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  /// run_id -> status of every recorded run.
  std::map<std::string, std::string> RecordedRuns() const;

  /// RecordedRuns() of the database at `path`, opened read-only: the file is not created or
  /// changed (empty when it or its runs table does not exist yet), so that a sweep can check a
  /// folder before it writes anything. @throws std::exception naming the path on SQLite errors.
  static std::map<std::string, std::string> ReadRecordedRuns(const std::string& path);

  /// Inserts or replaces the row of `record.run_id`, adding columns for new metrics fields.
  void Record(const RunRecord& record);

  /// Removes the rows whose ids are listed.
  void Remove(const std::vector<std::string>& run_ids);

  /// Stores a `sweep` table entry.
  void SetMeta(const std::string& key, const std::string& value);

  /// Column names of the runs table, in order.
  std::vector<std::string> Columns() const;

  /// Every row in run_index order, cells as the database holds them.
  std::vector<std::vector<CellValue>> Rows() const;

  /// The runs table as CSV text (header + one line per row; NULL = empty field).
  std::string ToCsv() const;

  const std::string& path() const { return path_; }

 private:
  void CreateSchema(const std::vector<std::string>& param_keys);
  void Exec(const std::string& sql) const;
  void EnsureColumn(const std::string& name);

  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<std::string> columns_;
};

}  // namespace rgbdlab::eval
