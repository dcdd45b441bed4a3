#include "bbip/host/dataset.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include "bbip/blob/file_output.hpp"

namespace bbip::host {
namespace {

std::string locate(const std::string& file, std::size_t line, std::size_t column) {
  std::string s = file;
  if (line > 0) s.append(":").append(std::to_string(line));
  if (column > 0) s.append(":").append(std::to_string(column));
  return s;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return out;
    }
    out.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

std::vector<std::filesystem::path> sorted_entries(const std::filesystem::path& dir,
                                                  bool directories) {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (directories ? e.is_directory() : (e.is_regular_file() && e.path().extension() == ".csv")) {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

DataError::DataError(std::string file, std::size_t line, std::size_t column,
                     const std::string& message)
    : std::runtime_error(locate(file, line, column) + ": " + message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      message_(message) {}

int CsvTable::column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

CsvTable read_csv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(file, 0, 0, "cannot open file");
  CsvTable table;
  table.path = path;

  std::string line;
  if (!std::getline(in, line) || trim(line).empty()) {
    throw DataError(file, 1, 0, "file is empty (expected a header row starting with 't')");
  }
  std::set<std::string> seen;
  const auto head = split(line);
  for (std::size_t c = 0; c < head.size(); ++c) {
    std::string name(head[c]);
    if (name.empty()) throw DataError(file, 1, c + 1, "empty column name in header");
    if (!seen.insert(name).second) {
      throw DataError(file, 1, c + 1, "duplicate column '" + name + "'");
    }
    table.header.push_back(std::move(name));
  }
  if (table.header.front() != "t") {
    throw DataError(file, 1, 1, "first column must be 't', found '" + table.header.front() + "'");
  }

  const std::size_t width = table.header.size();
  std::vector<double> cells;
  std::size_t rows = 0;
  std::size_t lineno = 1;
  double prev_t = 0.0;
  while (std::getline(in, line)) {
    ++lineno;
    if (trim(line).empty()) continue;  // blank lines (e.g. a trailing newline) are allowed
    const auto fields = split(line);
    if (fields.size() != width) {
      throw DataError(file, lineno, 0,
                      "row has " + std::to_string(fields.size()) + " fields, header has " +
                          std::to_string(width));
    }
    for (std::size_t c = 0; c < width; ++c) {
      const std::string_view f = fields[c];
      double v = 0.0;
      const auto* first = f.data();
      const auto* last = f.data() + f.size();
      if (!f.empty() && *first == '+') ++first;
      const auto [ptr, ec] = std::from_chars(first, last, v);
      if (f.empty() || ec != std::errc() || ptr != last) {
        throw DataError(file, lineno, c + 1,
                        "column '" + table.header[c] + "': not a number: '" + std::string(f) + "'");
      }
      if (!std::isfinite(v)) {
        throw DataError(
            file, lineno, c + 1,
            "column '" + table.header[c] + "': non-finite value '" + std::string(f) + "'");
      }
      cells.push_back(v);
    }
    const double t = cells[rows * width];
    if (rows > 0 && !(t > prev_t)) {
      throw DataError(file, lineno, 1,
                      "time 't' is not strictly increasing (" + std::to_string(t) + " after " +
                          std::to_string(prev_t) + ")");
    }
    prev_t = t;
    ++rows;
  }
  if (rows == 0) throw DataError(file, 2, 0, "no data rows after the header");
  table.values.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(width));
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < width; ++c) {
      table.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          cells[r * width + c];
    }
  }
  return table;
}

void write_csv(const std::filesystem::path& path, const std::vector<std::string>& header,
               const Eigen::MatrixXd& values, int decimals) {
  std::string out;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (c) out += ',';
    out += header[c];
  }
  out += '\n';
  char buf[64];
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      if (c) out += ',';
      double v = values(r, c);
      if (v == 0.0) v = 0.0;  // no "-0.000000"
      const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
      std::string_view sv(buf, static_cast<std::size_t>(res.ptr - buf));
      if (sv.find_first_not_of("-0.") == std::string_view::npos && sv.front() == '-') {
        sv.remove_prefix(1);  // a value that rounds to zero is written as 0.000000
      }
      out += sv;
    }
    out += '\n';
  }
  blob::write_file_atomically(path, out);
}

Demo select_columns(const CsvTable& table, const ColumnSpec& spec, const std::string& label) {
  std::vector<std::string> missing;
  auto pick = [&](const std::vector<std::string>& names) {
    Eigen::MatrixXd m(table.values.rows(), static_cast<Eigen::Index>(names.size()));
    for (std::size_t i = 0; i < names.size(); ++i) {
      const int c = table.column(names[i]);
      if (c < 0) {
        missing.push_back(names[i]);
        continue;
      }
      m.col(static_cast<Eigen::Index>(i)) = table.values.col(c);
    }
    return m;
  };
  Demo d;
  d.path = table.path;
  d.label = label;
  d.t = table.values.col(0);
  d.observed = pick(spec.observed);
  d.controlled = pick(spec.controlled);
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing)
      list += (list.empty() ? "'" : ", '") + m + "'";
    throw DataError(table.path.string(), 1, 0,
                    "the config names column(s) " + list + " that this file does not have");
  }
  return d;
}

std::vector<const Demo*> Dataset::demos_of(const std::string& label) const {
  std::vector<const Demo*> out;
  for (const auto& d : demos) {
    if (d.label == label) out.push_back(&d);
  }
  return out;
}

Dataset subset(const Dataset& data, const std::vector<const Demo*>& demos) {
  Dataset out;
  out.root = data.root;
  out.classes = data.classes;
  std::vector<const Demo*> sorted = demos;
  auto rank = [&](const Demo* d) {
    return std::find(data.classes.begin(), data.classes.end(), d->label) - data.classes.begin();
  };
  std::sort(sorted.begin(), sorted.end(), [&](const Demo* a, const Demo* b) {
    return rank(a) != rank(b) ? rank(a) < rank(b) : a->path < b->path;
  });
  for (const auto* d : sorted)
    out.demos.push_back(*d);
  return out;
}

Dataset read_dataset(const std::filesystem::path& root, const ColumnSpec& spec,
                     bool include_switching) {
  if (!std::filesystem::is_directory(root)) {
    throw DataError(root.string(), 0, 0, "not a dataset directory");
  }
  Dataset ds;
  ds.root = root;
  auto read_folder = [&](const std::filesystem::path& dir, const std::string& label,
                         std::vector<Demo>& into) {
    const auto files = sorted_entries(dir, false);
    if (files.empty()) throw DataError(dir.string(), 0, 0, "folder holds no .csv demos");
    for (const auto& f : files)
      into.push_back(select_columns(read_csv(f), spec, label));
  };
  for (const auto& dir : sorted_entries(root, true)) {
    const std::string name = dir.filename().string();
    if (name == "switching") {
      if (!include_switching) continue;
      for (const auto& tdir : sorted_entries(dir, true)) {
        ds.transitions.push_back(tdir.filename().string());
        read_folder(tdir, tdir.filename().string(), ds.switching);
      }
      continue;
    }
    ds.classes.push_back(name);
    read_folder(dir, name, ds.demos);
  }
  if (ds.classes.empty()) {
    throw DataError(root.string(), 0, 0, "no class folders (expected <dataset>/<class>/*.csv)");
  }
  return ds;
}

}  // namespace bbip::host
