// triallog/camera_io.h: a stop's image and painted class mask, and the errors for bad files.
#include "triallog/camera_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace lagr::triallog {
namespace {

namespace fs = std::filesystem;

class CameraIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lagr_camera_io_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "camera/left");
    fs::create_directories(dir_ / "labels/left");
    log_.dir = dir_.string();
    ExteroStop e;
    e.stop = 2;
    e.left = "camera/left/stop_002.png";
    e.left_label = "labels/left/stop_002.png";
    log_.extero.push_back(e);
    cv::Mat img(4, 6, CV_8UC3, cv::Scalar(10, 20, 30));
    cv::imwrite((dir_ / e.left).string(), img);
    mask_ = cv::Mat(4, 6, CV_8UC3, cv::Scalar(0, 0, 0));
    const auto g = ClassColorBgr(TerrainClass::kGrass);
    const auto b = ClassColorBgr(TerrainClass::kBramble);
    mask_.at<cv::Vec3b>(1, 2) = {g[0], g[1], g[2]};
    mask_.at<cv::Vec3b>(3, 5) = {b[0], b[1], b[2]};
    cv::imwrite((dir_ / e.left_label).string(), mask_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string Message(const std::function<void()>& f) {
    try {
      f();
    } catch (const TrialLogError& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
  TrialLog log_;
  cv::Mat mask_;
};

TEST_F(CameraIoTest, ReadsImageAndMask) {
  const cv::Mat img = ReadStopImage(log_, 2, "left");
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 20, 30));
  const cv::Mat m = ReadStopClassMask(log_, 2, "left");
  ASSERT_EQ(m.type(), CV_8UC1);
  EXPECT_EQ(m.at<uint8_t>(1, 2), static_cast<int>(TerrainClass::kGrass));
  EXPECT_EQ(m.at<uint8_t>(3, 5), static_cast<int>(TerrainClass::kBramble));
  EXPECT_EQ(m.at<uint8_t>(0, 0), kNoClassIndex);
}

TEST_F(CameraIoTest, ErrorsNameTheFile) {
  EXPECT_NE(
      Message([&] { ReadStopImage(log_, 3, "left"); }).find("trial.yaml: error: extero: no stop 3"),
      std::string::npos);
  EXPECT_NE(Message([&] { ReadStopImage(log_, 2, "right"); }).find("has no right image"),
            std::string::npos);
  EXPECT_NE(Message([&] { ReadStopImage(log_, 2, "middle"); }).find("no camera \"middle\""),
            std::string::npos);
  fs::remove(dir_ / "camera/left/stop_002.png");
  EXPECT_NE(Message([&] {
              ReadStopImage(log_, 2, "left");
            }).find("camera/left/stop_002.png: error: no such file"),
            std::string::npos);
}

TEST_F(CameraIoTest, RejectsUnknownMaskColourAndSize) {
  mask_.at<cv::Vec3b>(2, 4) = {1, 2, 3};
  cv::imwrite((dir_ / "labels/left/stop_002.png").string(), mask_);
  EXPECT_NE(Message([&] { ReadStopClassMask(log_, 2, "left"); })
                .find("labels/left/stop_002.png: error: pixel (4, 2): colour (B, G, R) = (1, 2, 3) "
                      "is no class colour"),
            std::string::npos);
  cv::imwrite((dir_ / "labels/left/stop_002.png").string(), cv::Mat(5, 6, CV_8UC3, cv::Scalar(0)));
  EXPECT_NE(Message([&] {
              ReadStopClassMask(log_, 2, "left");
            }).find("mask is 6x5 px but the image is 6x4"),
            std::string::npos);
}

}  // namespace
}  // namespace lagr::triallog
