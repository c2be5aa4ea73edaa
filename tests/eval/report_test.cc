// Tests for the report writers: Table 1 rebuilt from the paper's own per-dog numbers must print the paper's
// percentile rows; summary.json has issue 4's shape; the sweep CSV and the figures are written (gnuplot runs).
#include "eval/figures.h"
#include "eval/report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace reckon {
namespace {

// Table 1 prints two decimals; a percentile of rounded inputs can be off by the input and output rounding.
constexpr double kTable1Rounding = 0.01;
// The % difference recomputed from rounded d_t and d_a: an error of 0.005 km in each, on the shortest d_t
// (10.67 km), moves 100·(d_t − d_a)/d_t by up to 100·0.005·(1 + d_a/d_t)/d_t < 0.1 percentage points.
constexpr double kPercentRounding = 0.1;

struct PaperDog {
  double d_t_km;
  double dcdr_rms_m, dcdr_d_a_km, dcdr_dp;
  double gps_rms_m, gps_d_a_km, gps_dp;
};

// Dewhurst et al. (2016) Table 1, dogs 1–9, 12 fixes per hour.
const PaperDog kPaper[] = {
    {16.15, 37.51, 16.77, 1.04, 220.23, 8.76, 0.54},  {21.13, 26.30, 21.17, 1.00, 369.43, 11.55, 0.55},
    {10.67, 32.29, 10.43, 0.98, 158.07, 3.78, 0.35},  {11.87, 19.94, 12.41, 1.05, 233.48, 7.08, 0.60},
    {19.52, 15.01, 20.42, 1.05, 433.99, 13.59, 0.70}, {13.49, 29.14, 12.86, 0.95, 274.96, 8.36, 0.62},
    {16.42, 23.99, 16.34, 0.99, 222.82, 8.00, 0.49},  {18.68, 20.09, 18.84, 1.01, 293.89, 11.41, 0.61},
    {21.36, 26.82, 21.35, 1.00, 463.25, 10.89, 0.51},
};

TrackScore Score(double rms_m, double d_a_km, double d_t_km, double dp) {
  TrackScore s;
  s.rms_m = rms_m;
  s.d_a_m = d_a_km * 1000.0;
  s.d_t_m = d_t_km * 1000.0;
  s.dp = dp;
  s.n_seconds = 3600;
  s.sum_sq_m2 = rms_m * rms_m * 3600;
  return s;
}

std::vector<MethodRateResult> PaperResults(bool with_true) {
  MethodRateResult dcdr{"dcdr", 12.0, {}};
  MethodRateResult gps{"gps", 12.0, {}};
  for (int i = 0; i < 9; ++i) {
    const PaperDog& d = kPaper[i];
    IndividualScore a;
    a.individual = "dog" + std::to_string(i + 1);
    a.trials_scored = {"t2", "t3"};
    a.training_trial = "t1";
    a.vs_gps = Score(d.dcdr_rms_m, d.dcdr_d_a_km, d.d_t_km, d.dcdr_dp);
    IndividualScore b = a;
    b.training_trial = "";
    b.vs_gps = Score(d.gps_rms_m, d.gps_d_a_km, d.d_t_km, d.gps_dp);
    if (with_true) {
      a.has_vs_true = true;
      a.vs_true = Score(d.dcdr_rms_m / 2, d.dcdr_d_a_km, d.d_t_km, d.dcdr_dp);
    }
    dcdr.individuals.push_back(a);
    gps.individuals.push_back(b);
  }
  // Another rate so that the table has to choose.
  MethodRateResult gps2 = gps;
  gps2.fixes_per_hour = 2.0;
  for (auto& s : gps2.individuals) s.vs_gps.rms_m *= 5;
  return {dcdr, gps, gps2};
}

std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

TEST(Table1, CsvPercentileRowsMatchThePaper) {
  Table1Options options;
  options.methods = {"dcdr", "gps"};
  const auto rows = ParseCsv(Table1Csv(PaperResults(false), options));
  ASSERT_EQ(rows.size(), 1u + 9u + 3u);
  const auto& header = rows[0];
  auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  // The paper's 25th / median / 75th rows for a few columns of each block.
  struct Expect {
    const char* column;
    double p25, median, p75;
    double tolerance = kTable1Rounding;
  };
  const Expect expected[] = {
      {"d_t_km", 13.08, 16.42, 19.92},        {"dcdr_rms_m", 20.05, 26.30, 29.93},
      {"dcdr_d_a_km", 12.75, 16.77, 20.61},   {"dcdr_diff_km", -0.56, -0.04, 0.12},
      {"dcdr_diff_pct", -4.01, -0.20, 0.96, kPercentRounding},  {"dcdr_dp", 0.99, 1.00, 1.04},
      {"gps_rms_m", 222.17, 274.96, 385.57},  {"gps_d_a_km", 7.77, 8.76, 11.45},
      {"gps_diff_km", 5.73, 7.26, 8.71},      {"gps_diff_pct", 38.67, 45.32, 49.60, kPercentRounding},
      {"gps_dp", 0.50, 0.55, 0.61},
  };
  EXPECT_EQ(rows[10][0], "p25");
  EXPECT_EQ(rows[11][0], "median");
  EXPECT_EQ(rows[12][0], "p75");
  for (const Expect& e : expected) {
    const std::size_t c = col(e.column);
    // d_t − d_a and % are computed from the rounded d_t and d_a here, as a reader of the table would.
    EXPECT_NEAR(std::stod(rows[10][c]), e.p25, e.tolerance) << e.column;
    EXPECT_NEAR(std::stod(rows[11][c]), e.median, e.tolerance) << e.column;
    EXPECT_NEAR(std::stod(rows[12][c]), e.p75, e.tolerance) << e.column;
  }
  // Dog 1's row: % difference = 100·(16.15 − 16.77)/16.15 = −3.839.
  EXPECT_EQ(rows[1][0], "dog1");
  EXPECT_EQ(rows[1][1], "t1");
  EXPECT_NEAR(std::stod(rows[1][col("dcdr_diff_pct")]), 100.0 * (16.15 - 16.77) / 16.15, 1e-4);
}

TEST(Table1, MarkdownHasThePapersLayoutAndMarks) {
  auto results = PaperResults(false);
  results[0].individuals[2].trained_and_scored = true;
  results[1].individuals[4].vs_gps.d_t_m += 50.0;  // GPS scored something else for dog5
  Table1Options options;
  options.seed = 20160711;
  const std::string md = Table1Markdown(results, options);
  EXPECT_NE(md.find("| Individual | Training trial | Trials scored | d_t (km) | DCDR 2D-RMS (m)"), std::string::npos)
      << md;
  EXPECT_NE(md.find("GPS D_p |"), std::string::npos);
  EXPECT_NE(md.find("| median | | | 16.42 | 26.30 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 25th percentile |"), std::string::npos);
  EXPECT_NE(md.find("| 75th percentile |"), std::string::npos);
  EXPECT_NE(md.find("seed 20160711"), std::string::npos);
  EXPECT_NE(md.find("| dog3 | t1 * |"), std::string::npos) << md;
  EXPECT_NE(md.find("| dog5 † |"), std::string::npos) << md;
  EXPECT_NE(md.find("single trial"), std::string::npos);
}

TEST(Table1, RefusesMissingRateOrMethod) {
  Table1Options options;
  options.fixes_per_hour = 60.0;
  EXPECT_THROW(Table1Markdown(PaperResults(false), options), InputError);
  options.fixes_per_hour = 12.0;
  options.methods = {"smoother"};
  EXPECT_THROW(Table1Csv(PaperResults(false), options), InputError);
  options.fixes_per_hour = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
}

TEST(SummaryJson, HasIssueFoursShape) {
  const BatteryModel battery;
  const nlohmann::json j = SummaryJson(PaperResults(false), 99, battery);
  EXPECT_NEAR(j["methods"]["gps"]["12"]["rms_m"]["median"].get<double>(), 274.96, 1e-9);
  EXPECT_NEAR(j["methods"]["gps"]["12"]["rms_m"]["p25"].get<double>(), 222.17, kTable1Rounding);
  EXPECT_NEAR(j["methods"]["dcdr"]["12"]["dp"]["p75"].get<double>(), 1.04, kTable1Rounding);
  EXPECT_NEAR(j["methods"]["dcdr"]["12"]["distance_km"]["median"].get<double>(), 16.77, 1e-9);
  EXPECT_TRUE(j["methods"]["gps"].contains("2"));
  EXPECT_EQ(j["trials_scored"].get<int>(), 18);  // 9 dogs × {t2, t3}
  EXPECT_EQ(j["seed"].get<int>(), 99);
  EXPECT_FALSE(j.contains("methods_vs_true"));
  EXPECT_NEAR(j["methods"]["gps"]["12"]["battery_life_days"].get<double>(), BatteryLifeDays(battery, 12, false),
              1e-9);
  EXPECT_NEAR(j["methods"]["dcdr"]["12"]["battery_life_days"].get<double>(), BatteryLifeDays(battery, 12, true),
              1e-9);
  const nlohmann::json t = SummaryJson(PaperResults(true), 99, battery);
  ASSERT_TRUE(t.contains("methods_vs_true"));
  EXPECT_NEAR(t["methods_vs_true"]["dcdr"]["12"]["rms_m"]["median"].get<double>(), 26.30 / 2, 1e-9);
  EXPECT_FALSE(t["methods_vs_true"].contains("gps"));  // no individual has a true-path score for GPS here
}

TEST(SummaryJson, NanBecomesNull) {
  MethodRateResult r{"dr", 12.0, {}};
  IndividualScore s;
  s.individual = "a";
  r.individuals.push_back(s);  // default score: NaN RMS and D_p
  const nlohmann::json j = SummaryJson({r}, 1, BatteryModel{});
  // nlohmann keeps NaN as a number and writes it as null.
  EXPECT_EQ(j["methods"]["dr"]["12"]["rms_m"]["median"].dump(), "null");
}

TEST(RateKey, IntegersWithoutPointOthersShortest) {
  EXPECT_EQ(RateKey(12.0), "12");
  EXPECT_EQ(RateKey(720.0), "720");
  EXPECT_EQ(RateKey(0.5), "0.5");
  EXPECT_EQ(RateKey(1.0 / 3.0), "0.3333333333333333");
}

TEST(SweepCsv, OneRowPerMethodRateAndReference) {
  const BatteryModel battery;
  const auto rows = ParseCsv(SweepCsv(PaperResults(true), battery));
  // header + 3 against GPS + 1 against the true path (only DCDR has one).
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0][0], "reference");
  EXPECT_EQ(rows[0].back(), "battery_life_days");
  EXPECT_EQ(rows[1][0], "gps_1hz");
  EXPECT_EQ(rows[1][1], "dcdr");
  EXPECT_EQ(rows[1][2], "12");
  EXPECT_NEAR(std::stod(rows[1][5]), 26.30, 1e-4);
  EXPECT_NEAR(std::stod(rows[1].back()), BatteryLifeDays(battery, 12, true), 0.005);
  EXPECT_EQ(rows[4][0], "true_path");
  const std::string text = SweepText(PaperResults(false), battery);
  EXPECT_NE(text.find("DCDR"), std::string::npos);
  EXPECT_NE(text.find("months"), std::string::npos);
}

// An individual whose score is NaN (no second of the reference in its span) is left out of n, as the percentiles
// leave it out of their values: n and the quartiles describe the same individuals.
TEST(SweepCsv, AnIndividualWithoutAScoreIsNotCounted) {
  std::vector<MethodRateResult> results = PaperResults(true);
  results[0].individuals[4].vs_true.rms_m = kNaN;
  results[0].individuals[4].vs_true.dp = kNaN;
  const auto rows = ParseCsv(SweepCsv(results, BatteryModel{}));
  ASSERT_EQ(rows.size(), 5u);
  const auto& header = rows[0];
  const std::size_t n_col =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), "n_individuals") - header.begin());
  ASSERT_LT(n_col, header.size());
  EXPECT_EQ(rows[1][n_col], "9");  // Against the 1 Hz GPS every one has a score.
  EXPECT_EQ(rows[4][0], "true_path");
  EXPECT_EQ(rows[4][n_col], "8");
}

bool IsPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && magic[0] == '\x89' && magic[1] == 'P' && magic[2] == 'N' && magic[3] == 'G';
}

std::string TestDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(RECKON_TEST_TMP) / "report_test" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

TEST(Figures, SweepFiguresArePngImages) {
  const std::string dir = TestDir("sweep");
  const FigureSummary s = WriteSweepFigures(PaperResults(false), dir, "sweep", FigureOptions{});
  ASSERT_TRUE(s.ok) << s.message;
  ASSERT_EQ(s.images.size(), 2u);
  for (const std::string& image : s.images) EXPECT_TRUE(IsPng(image)) << image;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "sweep.gp"));
}

TEST(Figures, SvgToo) {
  const std::string dir = TestDir("svg");
  FigureOptions options;
  options.format = "svg";
  const FigureSummary s = WritePathFigure("a square", {{"truth", {{0, 0, 0, kNaN}, {1, 0, 10, kNaN},
                                                                    {2, 10, 10, kNaN}, {3, 10, 0, kNaN}},
                                                        PathStyle::kLine}},
                                          dir, "path", options);
  ASSERT_TRUE(s.ok) << s.message;
  std::ifstream in(s.images[0]);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("<svg"), std::string::npos);
}

TEST(Figures, MissingGnuplotIsReportedNotThrown) {
  const std::string dir = TestDir("missing");
  FigureOptions options;
  options.gnuplot = "/nonexistent/gnuplot";
  const FigureSummary s = WriteSweepFigures(PaperResults(false), dir, "sweep", options);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("gnuplot"), std::string::npos) << s.message;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "sweep.gp"));  // a person can still run it
}

TEST(Figures, AGnuplotThatDiesMidwayLeavesNoImage) {
  // A stand-in gnuplot that starts the image and then fails, as a killed or crashing gnuplot would.
  const std::string dir = TestDir("dies");
  const std::string fake = dir + "/dying-gnuplot.sh";
  {
    std::ofstream script(fake);
    // It writes part of the first image the script names, under the name the script gives, then exits non-zero.
    script << "#!/bin/sh\nf=$(sed -n \"s/^set output '\\(.*\\)'$/\\1/p\" \"$1\" | head -n 1)\n"
           << "echo partial > \"$f\"\nexit 3\n";
  }
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  FigureOptions options;
  options.gnuplot = fake;
  const FigureSummary s = WriteSweepFigures(PaperResults(false), dir, "sweep", options);
  EXPECT_FALSE(s.ok);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find(".png"), std::string::npos) << "left behind: " << name;
  }
}

TEST(Figures, RefuseBadOptionsAndEmptyInput) {
  const std::string dir = TestDir("bad");
  FigureOptions options;
  options.format = "gif";
  EXPECT_THROW(WriteSweepFigures(PaperResults(false), dir, "x", options), InputError);
  EXPECT_THROW(WriteSweepFigures({}, dir, "x", FigureOptions{}), InputError);
  EXPECT_THROW(WritePathFigure("t", {}, dir, "p", FigureOptions{}), InputError);
  EXPECT_THROW(WriteSweepFigures(PaperResults(false), dir + "/does-not-exist", "x", FigureOptions{}), InputError);
}

}  // namespace
}  // namespace reckon
