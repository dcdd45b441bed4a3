// Demonstration datasets on disk (DESIGN.md section 3):
//   <dataset>/<class>/<demo>.csv                  non-switching demos, one folder per class
//   <dataset>/switching/<transition>/<demo>.csv   switching demos (evaluation only)
// Every CSV: a header row, first column `t` (seconds, strictly increasing), then one column per
// degree of freedom, SI units. Errors are DataError with file, line and column.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace bbip::host {

// A located data error. line/column are 1-based; 0 means "not applicable".
class DataError : public std::runtime_error {
 public:
  DataError(std::string file, std::size_t line, std::size_t column, const std::string& message);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::size_t line_;
  std::size_t column_;
  std::string message_;
};

// A parsed CSV: header names and a row-major table of finite numbers (column 0 is `t`).
struct CsvTable {
  std::filesystem::path path;
  std::vector<std::string> header;
  Eigen::MatrixXd values;  // rows = samples, cols = header.size()

  // Index of a column by name, or -1.
  int column(const std::string& name) const;
};

// Reads and validates one demo CSV: non-empty, header with unique non-empty names starting with
// `t`, every row as wide as the header, every cell a finite number, `t` strictly increasing, at
// least one data row.
CsvTable read_csv(const std::filesystem::path& path);

// Writes a CSV in the same format (fixed-point, `decimals` places).
void write_csv(const std::filesystem::path& path, const std::vector<std::string>& header,
               const Eigen::MatrixXd& values, int decimals = 6);

// Which columns a model observes and controls.
struct ColumnSpec {
  std::vector<std::string> observed;
  std::vector<std::string> controlled;
};

struct Demo {
  std::filesystem::path path;
  std::string label;           // class name, or the transition name for switching demos
  Eigen::VectorXd t;           // seconds
  Eigen::MatrixXd observed;    // T x |observed|
  Eigen::MatrixXd controlled;  // T x |controlled|
  std::size_t frames() const { return static_cast<std::size_t>(t.size()); }
};

// The tick nearest time t of a clock ticking every period_s from t0: how the replay places a
// frame on its ticks and how the trainer counts a demo's ticks (timestamps written with 6
// decimals fall short of whole periods by up to 4e-5 ticks, so flooring would lose one).
inline long tick_of(double t0, double t, double period_s) {
  return std::lround((t - t0) / period_s);
}

// Picks the spec's columns out of a table; throws DataError (line 1, the header) naming every
// column the spec asks for that the file does not have.
Demo select_columns(const CsvTable& table, const ColumnSpec& spec, const std::string& label);

struct Dataset {
  std::filesystem::path root;
  std::vector<std::string> classes;      // sorted folder names, excluding `switching`
  std::vector<Demo> demos;               // non-switching, grouped by class, files sorted
  std::vector<std::string> transitions;  // sorted folder names under switching/
  std::vector<Demo> switching;

  std::vector<const Demo*> demos_of(const std::string& label) const;
};

// A dataset of some of `data`'s class demos (copied; grouped by class, files sorted), with its
// root and classes and no switching demos: a fold of a cross-validation, the training demos of an
// evaluation.
Dataset subset(const Dataset& data, const std::vector<const Demo*>& demos);

// Reads a dataset directory. Every class folder must hold at least one CSV; files are read in
// sorted order so results are deterministic.
Dataset read_dataset(const std::filesystem::path& root, const ColumnSpec& spec,
                     bool include_switching = true);

}  // namespace bbip::host
