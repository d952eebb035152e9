// perception/vae.h and vae_net.h: shapes, training, determinism, the model file.
#include "perception/vae.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/rng.h"

namespace lagr::perception {
namespace {

namespace fs = std::filesystem;

// Patches of a few smooth colour families (learnable structure for the loss to drop on).
PatchBytes Patches(int64_t n, uint64_t seed = 3) {
  PatchBytes p{n, std::vector<uint8_t>(size_t(n) * 28 * 28 * 3)};
  core::Rng rng(seed, "vae-test");
  size_t k = 0;
  for (int64_t i = 0; i < n; ++i) {
    const int fam = static_cast<int>(rng.Below(3));
    const double gx = rng.Uniform(-4, 4);
    for (int y = 0; y < 28; ++y)
      for (int x = 0; x < 28; ++x)
        for (int c = 0; c < 3; ++c) {
          const double v = (c == fam ? 190 : 50) + gx * (x - 14) + rng.Uniform(-10, 10);
          p.data[k++] = static_cast<uint8_t>(std::clamp(v, 0.0, 255.0));
        }
  }
  return p;
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lagr_vae_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Vae, ShapesAndDim) {
  auto net = std::make_shared<VaeNet>(VaeConfig{}, 1);
  const PatchBytes p = Patches(130);
  EXPECT_EQ(net->Encode(p, 2).size(), 130u * 50);
  EXPECT_EQ(net->Reconstruct(p, 2).data.size(), p.data.size());
  const auto f = MakeVaeFeatures(std::shared_ptr<const VaeNet>(net));
  EXPECT_EQ(f->Name(), "vae");
  EXPECT_EQ(f->Dim(), 50);
  EXPECT_EQ(f->PatchSize(), 28);
  cv::Mat img(60, 80, CV_8UC3);
  cv::randu(img, 0, 255);
  const std::vector<cv::Point> c = {{14, 14}, {40, 30}, {65, 45}};
  const auto rows = f->Compute(img, c, 2);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) EXPECT_EQ(r.size(), 50u);
  EXPECT_EQ(f->Compute(img, c, 1), rows);
  const std::vector<cv::Point> out = {{75, 30}};
  EXPECT_THROW(f->Compute(img, out, 1), std::invalid_argument);
  const cv::Mat fig = ReconstructionFigure(*net, Patches(10), 1, 2);
  EXPECT_EQ(fig.cols, 10 * (56 + 2) + 2);
  EXPECT_EQ(fig.rows, 2 * (56 + 2) + 2);
}

// The least the cross-entropy of non-binary targets can be: their entropy, per patch.
double EntropyPerPatch(const PatchBytes& p) {
  double h = 0;
  for (uint8_t b : p.data) {
    const double x = b / 255.0;
    if (x > 0 && x < 1) h -= x * std::log(x) + (1 - x) * std::log(1 - x);
  }
  return h / p.n;
}

TEST(Vae, ChannelsLastDecoderEqualsTorchsTransposedConvolutions) {
  const double d = DecoderFormsMaxDifference(4);
  EXPECT_LT(d, 1e-4);
  EXPECT_GE(d, 0.0);
}

TEST(Vae, LossDecreasesOnATinySet) {
  VaeNet net(VaeConfig{}, 5);
  const PatchBytes p = Patches(300);
  const double floor = EntropyPerPatch(p);
  const double before = net.Loss(p, 9, 2) - floor;
  VaeTrainOptions opt;
  opt.epochs = 8;
  opt.learning_rate = 1e-3;  // a tiny set: larger and more steps than the thesis's
  opt.batch = 20;
  opt.threads = 2;
  const std::vector<double> e = net.Train(p, opt);
  ASSERT_EQ(e.size(), 8u);
  const double after = net.Loss(p, 9, 2) - floor;
  EXPECT_LT(e.back(), e.front());
  // The loss above its floor: at least a third less.
  EXPECT_LT(after, 0.67 * before) << "before " << before << " after " << after;
}

TEST(Vae, IdenticalWeightsAtOneAndTwoThreads) {
  const PatchBytes p = Patches(400);
  VaeTrainOptions opt;
  opt.epochs = 2;
  std::string bytes[2];
  for (int t : {1, 2}) {
    VaeNet net(VaeConfig{}, 11);
    opt.threads = t;
    net.Train(p, opt);
    bytes[t - 1] = net.ParameterBytes();
    EXPECT_EQ(net.Encode(p, 1), net.Encode(p, 2));
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  VaeNet other(VaeConfig{}, 12);
  other.Train(p, opt);
  EXPECT_NE(other.ParameterBytes(), bytes[0]);  // the seed matters
}

TEST(Vae, SaveLoadRoundTripGivesIdenticalFeatures) {
  const fs::path d = TempDir("roundtrip");
  VaeNet net(VaeConfig{}, 2);
  const PatchBytes p = Patches(200);
  VaeTrainOptions opt;
  opt.epochs = 1;
  net.Train(p, opt);
  VaeModelInfo info;
  info.seed = 2;
  info.epochs = 1;
  SaveVaeModel((d / "vae.model").string(), net, info);
  auto [loaded, li] = LoadVaeModel((d / "vae.model").string());
  EXPECT_EQ(li.epochs, 1);
  EXPECT_EQ(li.latent, 50);
  EXPECT_EQ(loaded.ParameterBytes(), net.ParameterBytes());
  EXPECT_EQ(loaded.Encode(p, 2), net.Encode(p, 2));
  PatchFeatureOptions fo;
  fo.vae_model = (d / "vae.model").string();
  const auto f = MakePatchFeatures("vae", fo);
  cv::Mat img(40, 40, CV_8UC3, cv::Scalar(10, 120, 200));
  const std::vector<cv::Point> c = {{20, 20}};
  const auto z = net.Encode(ExtractPatchBytes(img, c, 28), 1);
  EXPECT_EQ(f->Compute(img, c, 1)[0], std::vector<double>(z.begin(), z.end()));
  fo.patch_px = 54;
  EXPECT_THROW(MakePatchFeatures("vae", fo), std::invalid_argument);
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadVaeModel(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Vae, BadModelFilesGiveClearErrors) {
  const fs::path d = TempDir("bad");
  const std::string good = (d / "good.model").string();
  SaveVaeModel(good, VaeNet(VaeConfig{}, 1), VaeModelInfo{});
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  auto write = [&](const std::string& name, const std::string& b) {
    std::ofstream((d / name).string(), std::ios::binary) << b;
    return (d / name).string();
  };
  const std::string missing = (d / "none.model").string();
  EXPECT_NE(ErrorOf(missing).find(missing + ": error: cannot open"), std::string::npos);
  const std::string foreign = write("foreign.model", "hello\n");
  EXPECT_NE(ErrorOf(foreign).find("not a lagrsim VAE model"), std::string::npos);
  const std::string cut = write("cut.model", bytes.substr(0, bytes.size() - 100));
  EXPECT_NE(ErrorOf(cut).find("truncated"), std::string::npos) << ErrorOf(cut);
  std::string flipped = bytes;
  flipped[flipped.size() - 2000] ^= 0x5a;
  const std::string bad = write("flipped.model", flipped);
  EXPECT_NE(ErrorOf(bad).find("corrupt"), std::string::npos) << ErrorOf(bad);
  std::string arch = bytes;
  arch.replace(arch.find("latent: 50"), 10, "latent: 40");
  const std::string wrong = write("arch.model", arch);
  EXPECT_NE(ErrorOf(wrong).find("wrong shape"), std::string::npos) << ErrorOf(wrong);
  EXPECT_NE(ErrorOf(wrong).find(wrong), std::string::npos);
}

TEST(Vae, TrainingPatchesComeFromTheChosenStops) {
  const fs::path d = TempDir("sample");
  triallog::TrialLog log;
  log.dir = d.string();
  for (int s = 0; s < 7; ++s) {
    cv::Mat img(50, 60, CV_8UC3, cv::Scalar(s, 2 * s, 3 * s));
    const std::string rel = "stop_" + std::to_string(s) + ".png";
    cv::imwrite((d / rel).string(), img);
    triallog::ExteroStop e;
    e.stop = s;
    e.left = rel;
    log.extero.push_back(e);
  }
  VaeDataOptions opt;
  opt.patches = 101;
  const auto data = SampleVaePatches({{"a", log}}, opt);
  ASSERT_EQ(data.images.size(), 5u);
  EXPECT_EQ(data.patches.n, 101);
  int64_t total = 0;
  for (const auto& im : data.images) total += im.patches;
  EXPECT_EQ(total, 101);
  // Each patch is flat with its stop's colour: R = 3 s.
  EXPECT_EQ(data.patches.data[0], 3 * data.images[0].stop);
  EXPECT_EQ(SampleVaePatches({{"a", log}}, opt).patches.data, data.patches.data);
  opt.camera = "right";
  EXPECT_THROW(SampleVaePatches({{"a", log}}, opt), std::runtime_error);
}

}  // namespace
}  // namespace lagr::perception
