// The dataset reader: every error case is located (file, line, column), plus the happy paths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../tools/scratch_dir.hpp"
#include "bbip/host/config.hpp"
#include "bbip/host/dataset.hpp"

namespace {

namespace fs = std::filesystem;
using bbip::host::DataError;

class DatasetTest : public ::testing::Test {
 protected:
  fs::path write(const std::string& rel, const std::string& text) {
    fs::path p = dir_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  // Expects read_csv to fail at (line, column) with a message containing `what`.
  void expect_error(const std::string& text, std::size_t line, std::size_t column,
                    const std::string& what) {
    const fs::path p = write("case.csv", text);
    try {
      bbip::host::read_csv(p);
      FAIL() << "accepted: " << text;
    } catch (const DataError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.column(), column) << e.what();
      EXPECT_NE(e.message().find(what), std::string::npos) << e.what();
      const std::string where = p.string() + ":" + std::to_string(line);
      EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
    }
  }

  // Per test; removed when the test ends, kept when it failed.
  const bbip::test::ScratchDir dir_{
      std::string("dataset_") + ::testing::UnitTest::GetInstance()->current_test_info()->name()};
};

TEST_F(DatasetTest, ReadsAValidFile) {
  const auto p = write("ok.csv", "t,a,b\n0,1.5,-2\n0.5, 2.5e-1 ,+3\r\n1.0,0,0\n\n");
  const auto t = bbip::host::read_csv(p);
  ASSERT_EQ(t.header, (std::vector<std::string>{"t", "a", "b"}));
  ASSERT_EQ(t.values.rows(), 3);
  EXPECT_DOUBLE_EQ(t.values(1, 1), 0.25);
  EXPECT_DOUBLE_EQ(t.values(1, 2), 3.0);
  EXPECT_EQ(t.column("b"), 2);
  EXPECT_EQ(t.column("zz"), -1);
}

TEST_F(DatasetTest, EmptyFile) {
  expect_error("", 1, 0, "empty");
}
TEST_F(DatasetTest, HeaderOnly) {
  expect_error("t,a\n", 2, 0, "no data rows");
}
TEST_F(DatasetTest, FirstColumnNotTime) {
  expect_error("time,a\n0,1\n", 1, 1, "first column");
}
TEST_F(DatasetTest, DuplicateColumn) {
  expect_error("t,a,b,a\n0,1,2,3\n", 1, 4, "duplicate column 'a'");
}
TEST_F(DatasetTest, EmptyColumnName) {
  expect_error("t,a,,b\n0,1,2,3\n", 1, 3, "empty column name");
}
TEST_F(DatasetTest, NonNumericCell) {
  expect_error("t,a,b\n0,1,2\n1,x1,2\n", 3, 2, "not a number");
}
TEST_F(DatasetTest, TrailingGarbageInCell) {
  expect_error("t,a\n0,1.0abc\n", 2, 2, "not a number");
}
TEST_F(DatasetTest, EmptyCell) {
  expect_error("t,a,b\n0,,2\n", 2, 2, "not a number");
}
TEST_F(DatasetTest, NaNCell) {
  expect_error("t,a,b\n0,1,2\n1,2,nan\n", 3, 3, "non-finite");
}
TEST_F(DatasetTest, InfCell) {
  expect_error("t,a\n0,-inf\n", 2, 2, "non-finite");
}
TEST_F(DatasetTest, HugeNumberIsNotFinite) {
  expect_error("t,a\n0,1e999\n", 2, 2, "not a number");
}
TEST_F(DatasetTest, TimeNotIncreasing) {
  expect_error("t,a\n0,1\n0.5,1\n0.5,1\n", 4, 1, "strictly increasing");
}
TEST_F(DatasetTest, TimeGoingBack) {
  expect_error("t,a\n0,1\n0.5,1\n0.2,1\n", 4, 1, "strictly increasing");
}
TEST_F(DatasetTest, RaggedRowShort) {
  expect_error("t,a,b\n0,1,2\n1,2\n", 3, 0, "2 fields, header has 3");
}
TEST_F(DatasetTest, RaggedRowLong) {
  expect_error("t,a\n0,1,2\n", 2, 0, "3 fields, header has 2");
}

TEST_F(DatasetTest, MissingFile) {
  EXPECT_THROW(bbip::host::read_csv(dir_ / "nope.csv"), DataError);
}

TEST_F(DatasetTest, MissingColumnsAreAllNamed) {
  const auto p = write("m.csv", "t,a,b\n0,1,2\n");
  const auto t = bbip::host::read_csv(p);
  try {
    bbip::host::select_columns(t, {{"a", "zz"}, {"b", "yy"}}, "c");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(e.message().find("'zz', 'yy'"), std::string::npos) << e.what();
  }
}

TEST_F(DatasetTest, SelectsColumnsInConfigOrder) {
  const auto t = bbip::host::read_csv(write("s.csv", "t,a,b,c\n0,1,2,3\n1,4,5,6\n"));
  const auto d = bbip::host::select_columns(t, {{"c", "a"}, {"b"}}, "x");
  EXPECT_EQ(d.observed(1, 0), 6.0);
  EXPECT_EQ(d.observed(1, 1), 4.0);
  EXPECT_EQ(d.controlled(0, 0), 2.0);
  EXPECT_EQ(d.t(1), 1.0);
}

TEST_F(DatasetTest, ReadsDatasetLayout) {
  write("ds/b_class/2.csv", "t,o,c\n0,1,2\n1,1,2\n");
  write("ds/b_class/1.csv", "t,o,c\n0,1,2\n");
  write("ds/a_class/x.csv", "t,c,o\n0,5,6\n");
  write("ds/switching/a_to_b/s.csv", "t,o,c\n0,1,2\n");
  write("ds/notes.txt", "ignored");
  write("ds/a_class/readme.md", "ignored");
  const auto ds = bbip::host::read_dataset(dir_ / "ds", {{"o"}, {"c"}});
  EXPECT_EQ(ds.classes, (std::vector<std::string>{"a_class", "b_class"}));
  ASSERT_EQ(ds.demos.size(), 3u);
  EXPECT_EQ(ds.demos[0].observed(0, 0), 6.0);       // column order from the config, not the file
  EXPECT_EQ(ds.demos[1].path.filename(), "1.csv");  // sorted
  EXPECT_EQ(ds.demos_of("b_class").size(), 2u);
  EXPECT_EQ(ds.transitions, (std::vector<std::string>{"a_to_b"}));
  ASSERT_EQ(ds.switching.size(), 1u);
  EXPECT_EQ(ds.switching[0].label, "a_to_b");
  const auto no_sw = bbip::host::read_dataset(dir_ / "ds", {{"o"}, {"c"}}, false);
  EXPECT_TRUE(no_sw.switching.empty());
}

TEST_F(DatasetTest, DatasetErrors) {
  EXPECT_THROW(bbip::host::read_dataset(dir_ / "none", {{"o"}, {"c"}}), DataError);
  fs::create_directories(dir_ / "empty_ds");
  EXPECT_THROW(bbip::host::read_dataset(dir_ / "empty_ds", {{"o"}, {"c"}}), DataError);
  fs::create_directories(dir_ / "ds2/cls");
  EXPECT_THROW(bbip::host::read_dataset(dir_ / "ds2", {{"o"}, {"c"}}), DataError);
  // A bad file deep in the tree is reported with its own path and line.
  write("ds3/cls/a.csv", "t,o,c\n0,1,2\n");
  const auto bad = write("ds3/cls/b.csv", "t,o,c\n0,1,2\n1,1,inf\n");
  try {
    bbip::host::read_dataset(dir_ / "ds3", {{"o"}, {"c"}});
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), bad.string());
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.column(), 3u);
  }
}

TEST_F(DatasetTest, WriteReadRoundTrip) {
  Eigen::MatrixXd m(3, 3);
  m << 0, 1.25, -3.5, 0.5, -0.0000001, 2, 1, 3.14159265, -2.718281828;
  const auto p = dir_ / "rt.csv";
  bbip::host::write_csv(p, {"t", "x", "y"}, m, 6);
  std::ifstream in(p);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text,
            "t,x,y\n0.000000,1.250000,-3.500000\n0.500000,0.000000,2.000000\n"
            "1.000000,3.141593,-2.718282\n");
  const auto t = bbip::host::read_csv(p);
  EXPECT_NEAR(t.values(2, 1), 3.141593, 1e-12);
}

TEST_F(DatasetTest, DefaultConfigLoads) {
  const auto cfg = bbip::host::load_config(bbip::host::default_config_path());
  EXPECT_EQ(cfg.columns.observed.size(), 9u);
  EXPECT_EQ(cfg.columns.controlled.size(), 14u);
  EXPECT_EQ(cfg.columns.controlled.front(), "left_s0");
  EXPECT_TRUE(fs::exists(cfg.robot.urdf)) << cfg.robot.urdf;
  EXPECT_EQ(cfg.robot.chains.size(), 2u);
}

TEST_F(DatasetTest, ConfigErrors) {
  auto bad = [&](const std::string& yaml, const std::string& what) {
    const auto p = write("c.yaml", yaml);
    try {
      bbip::host::load_config(p);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const bbip::host::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(p.string(), 0), 0u) << e.what();
    }
  };
  bad("dataset: {observed: [a], controlled: [b]}\nfilterr: {}\n",
      "unknown top-level key 'filterr'");
  bad("dataset: {observed: [], controlled: [b]}\n", "dataset.observed");
  bad("dataset: {controlled: [b]}\n", "dataset.observed");
  bad("dataset: {observed: [a, b], controlled: [b]}\n", "'b' named twice");
  bad("dataset: {observed: [t], controlled: [b]}\n", "'t' is time");
  bad("dataset: {observed: [a], controlled: [b]}\nrobot: {urdf: x.urdf}\n", "chains");
  bad("dataset: [unclosed\n", "c.yaml");
  bad("- just\n- a list\n", "mapping");
  EXPECT_THROW(bbip::host::load_config(dir_ / "none.yaml"), bbip::host::ConfigError);
}

TEST_F(DatasetTest, UnknownConfigColumnAgainstFile) {
  const auto cfg = bbip::host::load_config(
      write("c.yaml", "dataset: {observed: [o, ghost], controlled: [c]}\n"));
  const auto t = bbip::host::read_csv(write("d.csv", "t,o,c\n0,1,2\n"));
  try {
    bbip::host::check_columns(cfg, t);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(e.message().find("'ghost'"), std::string::npos);
  }
}

}  // namespace
