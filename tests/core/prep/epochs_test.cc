// Tests for the 2 s epochs: VeDBA against closed forms, coverage and gaps by exact counts, and the heading of a
// synthetic rotating collar against its known attitude.
#include "core/prep/epochs.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/prep/heading.h"
#include "tests/test_support.h"

namespace reckon {
namespace {

constexpr double kVedbaTolerance_g = 1e-12;
constexpr double kDeg = kPi / 180.0;
constexpr double kHeadingTolerance_rad = 0.1 * kDeg;
constexpr double kRateTolerance_hz = 1e-9;

// 50 Hz samples from t_begin (inclusive) to t_end (exclusive): a(t) per axis.
template <typename F>
Vec3Series Sample(double t_begin, double t_end, double rate_hz, F f) {
  Vec3Series s;
  for (long i = 0;; ++i) {
    const double t = t_begin + static_cast<double>(i) / rate_hz;
    if (t >= t_end) break;
    const Eigen::Vector3d v = f(t);
    s.push_back(t, v.x(), v.y(), v.z());
  }
  return s;
}

Vec3Series ConstantField(double t_begin, double t_end) {
  return Sample(t_begin, t_end, 15.0, [](double) { return Eigen::Vector3d(20.0, 0.0, 40.0); });
}

TEST(EpochsTest, VedbaOfSinusoidsMatchesClosedForm) {
  // Whole periods in each 2 s window: the window mean is the offset and mean(sin²) = 1/2 exactly.
  const double ax = 0.3, ay = 0.1, az = 0.45;
  const Vec3Series acc = Sample(1000.0, 1020.0, 50.0, [&](double t) {
    return Eigen::Vector3d(0.1 + ax * std::sin(2 * kPi * 2.0 * t), -0.05 + ay * std::cos(2 * kPi * 1.5 * t),
                           -1.0 + az * std::sin(2 * kPi * 3.0 * t + 0.4));
  });
  EpochSummary summary;
  const std::vector<Epoch> epochs =
      ComputeEpochs(acc, ConstantField(1000.0, 1020.0), MagCalibration(), EpochOptions(), &summary);
  ASSERT_EQ(epochs.size(), 10u);
  EXPECT_EQ(summary.epochs, 10u);
  EXPECT_EQ(summary.windows_skipped, 0u);
  EXPECT_NEAR(summary.accel_rate_hz, 50.0, kRateTolerance_hz);
  EXPECT_NEAR(summary.mag_rate_hz, 15.0, kRateTolerance_hz);
  const double expected = std::sqrt((ax * ax + ay * ay + az * az) / 2.0);
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    EXPECT_DOUBLE_EQ(epochs[k].t_s, 1000.0 + 2.0 * k);
    EXPECT_DOUBLE_EQ(epochs[k].dt_s, 2.0);
    EXPECT_NEAR(epochs[k].vedba_g, expected, kVedbaTolerance_g + test::FloatStorage(expected));
    EXPECT_FALSE(epochs[k].stationary);
  }
}

TEST(EpochsTest, ConstantAccelerationIsStationaryWithZeroVedba) {
  const Vec3Series acc = Sample(500.0, 510.0, 50.0, [](double) { return Eigen::Vector3d(0.1, -0.2, -0.97); });
  const std::vector<Epoch> epochs =
      ComputeEpochs(acc, ConstantField(500.0, 510.0), MagCalibration(), EpochOptions(), nullptr);
  ASSERT_EQ(epochs.size(), 5u);
  const double heading = TiltCompensatedHeading({0.1, -0.2, -0.97}, {20.0, 0.0, 40.0});
  for (const Epoch& e : epochs) {
    EXPECT_NEAR(e.vedba_g, 0.0, kVedbaTolerance_g);
    EXPECT_TRUE(e.stationary);
    EXPECT_NEAR(e.heading_rad, heading, 1e-12 + test::FloatStorage(heading));
  }
}

TEST(EpochsTest, StationaryThresholdIsStrict) {
  // VeDBA of a single-axis square wave ±a is exactly a.
  EpochOptions options;
  const Vec3Series acc = Sample(0.0, 4.0, 50.0, [&](double t) {
    const long i = std::lround(t * 50.0);
    return Eigen::Vector3d(i % 2 == 0 ? 0.02 : -0.02, 0.0, -1.0);
  });
  const std::vector<Epoch> epochs = ComputeEpochs(acc, ConstantField(0.0, 4.0), MagCalibration(), options, nullptr);
  ASSERT_EQ(epochs.size(), 2u);
  EXPECT_NEAR(epochs[0].vedba_g, 0.02, kVedbaTolerance_g + test::FloatStorage(0.02));
  options.stationary_vedba_g = 0.0201;
  EXPECT_TRUE(ComputeEpochs(acc, ConstantField(0.0, 4.0), MagCalibration(), options, nullptr)[0].stationary);
  options.stationary_vedba_g = 0.0199;
  EXPECT_FALSE(ComputeEpochs(acc, ConstantField(0.0, 4.0), MagCalibration(), options, nullptr)[0].stationary);
}

TEST(EpochsTest, WindowsStartAtTheFirstSampleFlooredToASecond) {
  // First sample at 100.37: window [100, 102) holds 1.63 s of data (81.5% >= 80%) and is kept.
  const Vec3Series acc = Sample(100.37, 106.0, 50.0, [](double) { return Eigen::Vector3d(0, 0, -1); });
  EpochSummary summary;
  const std::vector<Epoch> epochs =
      ComputeEpochs(acc, ConstantField(100.0, 106.0), MagCalibration(), EpochOptions(), &summary);
  ASSERT_EQ(epochs.size(), 3u);
  EXPECT_DOUBLE_EQ(epochs[0].t_s, 100.0);
  // Starting at 100.45 leaves 77.5%: that first window is skipped and counted.
  const Vec3Series late = Sample(100.45, 106.0, 50.0, [](double) { return Eigen::Vector3d(0, 0, -1); });
  const std::vector<Epoch> fewer =
      ComputeEpochs(late, ConstantField(100.0, 106.0), MagCalibration(), EpochOptions(), &summary);
  ASSERT_EQ(fewer.size(), 2u);
  EXPECT_DOUBLE_EQ(fewer[0].t_s, 102.0);
  EXPECT_EQ(summary.windows_skipped, 1u);
}

TEST(EpochsTest, GapsAreSkippedAndCounted) {
  // Data over [0, 40) with no samples in [10.5, 27.2): windows 10..26 (starts 10, 12, ..., 26) are skipped:
  // [10,12) keeps only 0.5 s, [12,14)..[24,26) are empty, [26,28) keeps 0.8 s.
  Vec3Series acc = Sample(0.0, 10.5, 50.0, [](double t) { return Eigen::Vector3d(0.1 * std::sin(9 * t), 0, -1); });
  const Vec3Series tail =
      Sample(27.2, 40.0, 50.0, [](double t) { return Eigen::Vector3d(0.1 * std::sin(9 * t), 0, -1); });
  for (std::size_t i = 0; i < tail.size(); ++i) acc.push_back(tail.t_s[i], tail.x[i], tail.y[i], tail.z[i]);
  EpochSummary summary;
  const std::vector<Epoch> epochs =
      ComputeEpochs(acc, ConstantField(0.0, 40.0), MagCalibration(), EpochOptions(), &summary);
  EXPECT_EQ(summary.windows_skipped, 9u);  // 10, 12, ..., 26
  EXPECT_EQ(epochs.size(), 11u);           // 0..8 (5) and 28..38 (6)
  for (const Epoch& e : epochs) EXPECT_TRUE(e.t_s + e.dt_s <= 10.5 || e.t_s >= 27.2) << e.t_s;
}

TEST(EpochsTest, MissingMagnetometerCoverageSkipsTheWindow) {
  const Vec3Series acc = Sample(0.0, 10.0, 50.0, [](double) { return Eigen::Vector3d(0, 0, -1); });
  Vec3Series mag = ConstantField(0.0, 4.0);
  const Vec3Series later = ConstantField(6.0, 10.0);
  for (std::size_t i = 0; i < later.size(); ++i) mag.push_back(later.t_s[i], later.x[i], later.y[i], later.z[i]);
  EpochSummary summary;
  const std::vector<Epoch> epochs = ComputeEpochs(acc, mag, MagCalibration(), EpochOptions(), &summary);
  EXPECT_EQ(epochs.size(), 4u);
  EXPECT_EQ(summary.windows_skipped, 1u);  // [4, 6)
  // No magnetometer at all: epochs keep their VeDBA, headings are NaN and counted.
  const std::vector<Epoch> blind = ComputeEpochs(acc, Vec3Series(), MagCalibration(), EpochOptions(), &summary);
  EXPECT_EQ(blind.size(), 5u);
  EXPECT_EQ(summary.heading_undefined, 5u);
  EXPECT_TRUE(std::isnan(summary.mag_rate_hz));
  EXPECT_TRUE(std::isnan(blind[0].heading_rad));
}

TEST(EpochsTest, AGapLongerThanGapSInsideALongEpochIsSkipped) {
  EpochOptions options;
  options.epoch_s = 60.0;
  options.min_coverage = 0.5;
  Vec3Series acc = Sample(0.0, 20.0, 50.0, [](double) { return Eigen::Vector3d(0, 0, -1); });
  const Vec3Series tail = Sample(26.0, 120.0, 50.0, [](double) { return Eigen::Vector3d(0, 0, -1); });
  for (std::size_t i = 0; i < tail.size(); ++i) acc.push_back(tail.t_s[i], tail.x[i], tail.y[i], tail.z[i]);
  EpochSummary summary;
  const std::vector<Epoch> epochs =
      ComputeEpochs(acc, ConstantField(0.0, 120.0), MagCalibration(), options, &summary);
  ASSERT_EQ(epochs.size(), 1u);  // [0, 60) holds a 6 s gap > gap_s = 5 s despite 90% coverage
  EXPECT_DOUBLE_EQ(epochs[0].t_s, 60.0);
  EXPECT_EQ(summary.windows_skipped, 1u);
}

// A collar turning at a constant rate, pitched and rolled, with a distorted magnetometer and its calibration.
TEST(EpochsTest, HeadingOfARotatingCollar) {
  const double rate = 5.0 * kDeg;  // rad/s, 10° per epoch
  const double pitch = 20.0 * kDeg, roll = -12.0 * kDeg, incl = 66.0 * kDeg;
  const auto attitude = [&](double t) {
    return (Eigen::AngleAxisd(0.3 + rate * t, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  };
  const Eigen::Vector3d field_ned = 48.0 * Eigen::Vector3d(std::cos(incl), 0.0, std::sin(incl));
  const Eigen::Matrix3d soft = Eigen::Vector3d(1.2, 0.9, 1.0).asDiagonal();
  const Eigen::Vector3d hard(10.0, -25.0, 7.0);
  MagCalibration cal;
  cal.method = "test";
  cal.bias = hard;
  cal.matrix = soft.inverse() / 48.0;
  const Vec3Series acc =
      Sample(0.0, 80.0, 50.0, [&](double t) { return Eigen::Vector3d(attitude(t).transpose() * Eigen::Vector3d(0, 0, -1)); });
  const Vec3Series mag = Sample(0.0, 80.0, 15.0, [&](double t) {
    return Eigen::Vector3d(soft * (attitude(t).transpose() * field_ned) + hard);
  });
  const std::vector<Epoch> epochs = ComputeEpochs(acc, mag, cal, EpochOptions(), nullptr);
  ASSERT_EQ(epochs.size(), 40u);
  for (const Epoch& e : epochs) {
    // The mean over a symmetric arc of headings points at the arc's middle: the mean magnetometer sample time.
    double sum_t = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < mag.size(); ++i) {
      if (mag.t_s[i] >= e.t_s && mag.t_s[i] < e.t_s + e.dt_s) {
        sum_t += mag.t_s[i];
        ++count;
      }
    }
    const double expected = WrapTwoPi(0.3 + rate * sum_t / count);
    EXPECT_LT(std::fabs(WrapPi(e.heading_rad - expected)), kHeadingTolerance_rad) << e.t_s;
  }
}

TEST(EpochsTest, EpochsFromCollarSummaries) {
  std::vector<CollarEpoch> collar(4);
  for (int k = 0; k < 4; ++k) {
    collar[k].t_s = 2000.0 + 2.0 * k;
    collar[k].vedba_g = 0.01 * k;
    collar[k].mean_acc_g = {0.0, 0.0, -1.0};
    collar[k].mean_mag = StoredVec3(5.0 + 20.0 * std::cos(k), 3.0 - 20.0 * std::sin(k), 40.0);
  }
  collar[2].vedba_g = kNaN;
  MagCalibration cal;
  cal.bias = Eigen::Vector3d(5.0, 3.0, 0.0);
  EpochSummary summary;
  const std::vector<Epoch> epochs = EpochsFromCollar(collar, cal, EpochOptions(), &summary);
  ASSERT_EQ(epochs.size(), 3u);
  EXPECT_EQ(summary.windows_skipped, 1u);
  EXPECT_EQ(summary.epochs, 3u);
  const int ks[] = {0, 1, 3};
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(epochs[i].t_s, collar[ks[i]].t_s);
    EXPECT_DOUBLE_EQ(epochs[i].vedba_g, collar[ks[i]].vedba_g);
    EXPECT_EQ(epochs[i].stationary, collar[ks[i]].vedba_g < 0.02);
    EXPECT_NEAR(epochs[i].heading_rad, WrapTwoPi(ks[i]), 1e-12);  // level: heading = atan2(−Hy, Hx)
  }
  const Vec3Series means = CollarEpochMeansAsSeries(collar);
  ASSERT_EQ(means.size(), 4u);
  EXPECT_DOUBLE_EQ(means.t_s[3], 2006.0);
  EXPECT_DOUBLE_EQ(means.y[1], collar[1].mean_mag.y);
  // A collar that stored 4 s epochs under a 2 s description is an error that says what to set.
  for (int k = 0; k < 4; ++k) collar[k].t_s = 2000.0 + 4.0 * k;
  try {
    EpochsFromCollar(collar, cal, EpochOptions(), nullptr);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("set epoch_s = 4"), std::string::npos) << e.what();
  }
  // One epoch 1 s after the one before, inside its 2 s window (the rest 2 s apart): refused with its time and row.
  std::vector<CollarEpoch> overlapping(40, collar[0]);
  for (std::size_t k = 0; k < overlapping.size(); ++k) overlapping[k].t_s = 2000.0 + 2.0 * static_cast<double>(k);
  overlapping[20].t_s -= 1.0;
  try {
    EpochsFromCollar(overlapping, cal, EpochOptions(), nullptr);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(t = 2039.000 s, data row 21) starts 1.000 s after"), std::string::npos)
        << e.what();
  }
}

TEST(EpochsTest, ConsumingCollarEpochsGivesTheSameEpochsAndEmptiesThem) {
  // More than one slab of released pages (65,536 epochs), with a skipped epoch on each side of a slab's end.
  std::vector<CollarEpoch> collar(200000);
  for (std::size_t k = 0; k < collar.size(); ++k) {
    collar[k].t_s = 2000.0 + 2.0 * static_cast<double>(k);
    collar[k].vedba_g = 0.001 * static_cast<double>(k % 50);
    collar[k].mean_acc_g = {0.1, 0.0, -1.0};
    collar[k].mean_mag = StoredVec3(20.0 * std::cos(0.001 * k), -20.0 * std::sin(0.001 * k), 40.0);
  }
  collar[65535].vedba_g = kNaN;
  collar[65536].vedba_g = kNaN;
  const MagCalibration cal;
  EpochSummary copied_summary, consumed_summary;
  const std::vector<Epoch> copied = EpochsFromCollar(collar, cal, EpochOptions(), &copied_summary);
  const std::vector<Epoch> consumed = EpochsFromCollar(std::move(collar), cal, EpochOptions(), &consumed_summary);
  EXPECT_TRUE(collar.empty());  // NOLINT(bugprone-use-after-move): emptying it is the contract.
  ASSERT_EQ(consumed.size(), copied.size());
  EXPECT_EQ(consumed_summary.windows_skipped, 2u);
  for (std::size_t i = 0; i < copied.size(); ++i) {
    ASSERT_EQ(consumed[i].t_s, copied[i].t_s) << i;
    ASSERT_EQ(consumed[i].vedba_g, copied[i].vedba_g) << i;
    ASSERT_EQ(consumed[i].heading_rad, copied[i].heading_rad) << i;
  }
}

TEST(EpochsTest, CollarEpochsCalibratedOnThreadsAreTheSameEpochs) {
  // Five slabs of 65,536 and a partial one, calibrated two or three threads at a time, with skipped epochs at slab
  // ends and inside slabs, and headings undefined (collar x vertical) in one slab only.
  std::vector<CollarEpoch> collar(5 * 65536 + 1234);
  for (std::size_t k = 0; k < collar.size(); ++k) {
    collar[k].t_s = 2000.0 + 2.0 * static_cast<double>(k);
    collar[k].vedba_g = 0.001 * static_cast<double>(k % 50);
    collar[k].mean_acc_g = StoredVec3(0.1 * std::sin(0.01 * k), 0.05, -1.0);
    collar[k].mean_mag = StoredVec3(20.0 * std::cos(0.001 * k), -20.0 * std::sin(0.001 * k), 40.0);
  }
  for (std::size_t k : {std::size_t{0}, std::size_t{65535}, std::size_t{65536}, std::size_t{200001}}) {
    collar[k].vedba_g = kNaN;
  }
  for (std::size_t k = 131072; k < 131080; ++k) collar[k].mean_acc_g = {-1.0, 0.0, 0.0};
  MagCalibration cal;
  cal.bias = Eigen::Vector3d(1.0, -2.0, 0.5);
  cal.matrix << 1.1, 0.01, 0.0, 0.01, 0.9, 0.02, 0.0, 0.02, 1.05;
  EpochSummary serial_summary;
  const std::vector<Epoch> serial = EpochsFromCollar(collar, cal, EpochOptions(), &serial_summary);
  EXPECT_EQ(serial_summary.windows_skipped, 4u);
  EXPECT_EQ(serial_summary.heading_undefined, 8u);
  for (unsigned threads : {1u, 2u, 3u}) {
    std::vector<CollarEpoch> copy = collar;
    EpochSummary summary;
    const std::vector<Epoch> epochs = EpochsFromCollar(std::move(copy), cal, EpochOptions(), &summary, threads);
    ASSERT_EQ(epochs.size(), serial.size()) << threads;
    EXPECT_EQ(summary.epochs, serial_summary.epochs);
    EXPECT_EQ(summary.windows_skipped, serial_summary.windows_skipped);
    EXPECT_EQ(summary.heading_undefined, serial_summary.heading_undefined);
    // Bit for bit (NaN headings too): an epoch is calibrated alone, whatever thread it falls to.
    const auto bits = [](double v) {
      std::uint64_t b;
      std::memcpy(&b, &v, sizeof b);
      return b;
    };
    for (std::size_t i = 0; i < serial.size(); ++i) {
      const Epoch& a = epochs[i];
      const Epoch& b = serial[i];
      ASSERT_TRUE(bits(a.t_s) == bits(b.t_s) && bits(a.dt_s) == bits(b.dt_s) && bits(a.vedba_g) == bits(b.vedba_g) &&
                  bits(a.heading_rad) == bits(b.heading_rad) && a.stationary == b.stationary &&
                  bits(a.gps_speed_mps) == bits(b.gps_speed_mps))
          << threads << " threads, epoch " << i;
    }
  }
}

TEST(EpochsTest, OptionsValidation) {
  std::string error;
  EXPECT_TRUE(EpochOptions().IsValid(&error));
  EpochOptions o;
  o.epoch_s = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("epoch_s"), std::string::npos);
  o = EpochOptions();
  o.min_coverage = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  o = EpochOptions();
  o.gap_s = -1.0;
  EXPECT_FALSE(o.IsValid(&error));
  o = EpochOptions();
  o.stationary_vedba_g = kNaN;
  EXPECT_FALSE(o.IsValid(&error));
  const Vec3Series acc = Sample(0.0, 4.0, 50.0, [](double) { return Eigen::Vector3d(0, 0, -1); });
  EXPECT_THROW(ComputeEpochs(acc, Vec3Series(), MagCalibration(), o, nullptr), InputError);
  EXPECT_THROW(EpochsFromCollar({}, MagCalibration(), o, nullptr), InputError);
  EXPECT_TRUE(ComputeEpochs(Vec3Series(), Vec3Series(), MagCalibration(), EpochOptions(), nullptr).empty());
}

}  // namespace
}  // namespace reckon
