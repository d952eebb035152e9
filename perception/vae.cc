#include "perception/vae.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/format.h"
#include "core/rng.h"
#include "triallog/camera_io.h"

namespace lagr::perception {

namespace {

constexpr const char* kHeaderEnd = "\n...\n";

// Indices into the stops of `log` that have an image of `camera`: a seeded random choice of
// at most `count`, in stop order.
std::vector<int> ChooseStops(const triallog::TrialLog& log, const VaeDataOptions& opt,
                             uint64_t locale_index) {
  std::vector<int> with;
  for (const auto& e : log.extero)
    if (!(opt.camera == "left" ? e.left : e.right).empty()) with.push_back(e.stop);
  core::Rng rng(opt.seed, "vae-stops", locale_index);
  for (size_t i = 0; i + 1 < with.size(); ++i)
    std::swap(with[i], with[i + rng.Below(with.size() - i)]);
  with.resize(std::min<size_t>(with.size(), std::max(0, opt.stops_per_locale)));
  std::sort(with.begin(), with.end());
  return with;
}

}  // namespace

PatchBytes ExtractPatchBytes(const cv::Mat& image, std::span<const cv::Point> centres, int size) {
  CheckPatches(image, centres, size);
  PatchBytes p{static_cast<int64_t>(centres.size()),
               std::vector<uint8_t>(centres.size() * size * size * 3)};
  size_t k = 0;
  for (const cv::Point& c : centres) {
    const cv::Rect r = PatchRect(c, size);
    for (int v = r.y; v < r.y + size; ++v) {
      const cv::Vec3b* row = image.ptr<cv::Vec3b>(v);
      for (int u = r.x; u < r.x + size; ++u)
        for (int ch = 2; ch >= 0; --ch) p.data[k++] = row[u][ch];  // BGR -> RGB
    }
  }
  return p;
}

VaeTrainingData SampleVaePatches(
    const std::vector<std::pair<std::string, triallog::TrialLog>>& logs,
    const VaeDataOptions& opt) {
  VaeTrainingData d;
  for (size_t l = 0; l < logs.size(); ++l)
    for (int stop : ChooseStops(logs[l].second, opt, l))
      d.images.push_back({logs[l].first, logs[l].second.dir, stop, 0});
  if (d.images.empty()) {
    std::string names;
    for (const auto& [n, log] : logs) names += (names.empty() ? "" : ", ") + log.dir;
    throw std::runtime_error("vae: no " + opt.camera + "-camera image in the logs " +
                             (names.empty() ? "(none given)" : names));
  }
  const int64_t n_img = static_cast<int64_t>(d.images.size());
  const int s = opt.patch_px;
  for (int64_t j = 0; j < n_img; ++j) {
    VaeImageSource& src = d.images[j];
    src.patches = opt.patches / n_img + (j < opt.patches % n_img ? 1 : 0);
    const auto& log = std::find_if(logs.begin(), logs.end(), [&](const auto& p) {
                        return p.second.dir == src.log_dir;
                      })->second;
    const cv::Mat img = triallog::ReadStopImage(log, src.stop, opt.camera);
    if (img.cols < s || img.rows < s)
      throw std::runtime_error(log.dir + ": stop " + std::to_string(src.stop) +
                               ": image smaller than a patch");
    core::Rng rng(opt.seed, "vae-patches", j);
    std::vector<cv::Point> centres(src.patches);
    for (auto& c : centres)
      c = {static_cast<int>(rng.Below(img.cols - s + 1)) + s / 2,
           static_cast<int>(rng.Below(img.rows - s + 1)) + s / 2};
    const PatchBytes p = ExtractPatchBytes(img, centres, s);
    d.patches.data.insert(d.patches.data.end(), p.data.begin(), p.data.end());
    d.patches.n += p.n;
  }
  return d;
}

void SaveVaeModel(const std::string& path, const VaeNet& net, VaeModelInfo info) {
  const VaeConfig& c = net.config();
  info.patch_px = c.patch_px;
  info.channels = c.channels;
  info.latent = c.latent;
  const std::string weights = net.SerializeParameters();
  info.weights_bytes = weights.size();
  info.weights_fnv1a = core::Hex64(core::HashName(weights));
  std::string bytes = "# lagrsim VAE model (perception/vae.h): YAML header, '...', weights\n";
  bytes += core::ToYaml(info);
  bytes += kHeaderEnd;
  bytes += weights;
  core::WriteFileAtomic(path, bytes);
}

std::pair<VaeNet, VaeModelInfo> LoadVaeModel(const std::string& path) {
  auto fail = [&](const std::string& m) { return std::runtime_error(path + ": error: " + m); };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail("cannot open the VAE model file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  const size_t end = bytes.find(kHeaderEnd);
  if (bytes.rfind("# lagrsim VAE model", 0) != 0 || end == std::string::npos)
    throw fail("not a lagrsim VAE model (no header line and '...' end of header)");
  VaeModelInfo info;
  YAML::Node root;
  try {
    root = YAML::Load(bytes.substr(0, end));
  } catch (const YAML::Exception& e) {
    throw fail("header: " + std::string(e.what()));
  }
  core::YamlReader reader(path);
  reader.ReadRoot(root, info);
  if (!reader.diagnostics().empty())
    throw core::ConfigError(core::SortedByPosition(reader.diagnostics()));
  const std::string weights = bytes.substr(end + std::string(kHeaderEnd).size());
  if (weights.size() != info.weights_bytes)
    throw fail("weights: " + std::to_string(weights.size()) + " bytes, the header says " +
               std::to_string(info.weights_bytes) + " (truncated or corrupt)");
  if (core::Hex64(core::HashName(weights)) != info.weights_fnv1a)
    throw fail("weights: hash " + core::Hex64(core::HashName(weights)) +
               " differs from the header's " + info.weights_fnv1a + " (corrupt)");
  VaeNet net(VaeConfig{info.patch_px, info.channels, info.latent}, info.seed);
  try {
    net.DeserializeParameters(weights);
  } catch (const std::exception& e) {
    throw fail(std::string("weights: ") + e.what());
  }
  return {std::move(net), info};
}

namespace {

class VaeFeatures final : public PatchFeatures {
 public:
  explicit VaeFeatures(std::shared_ptr<const VaeNet> net) : net_(std::move(net)) {}
  std::string Name() const override { return "vae"; }
  int Dim() const override { return net_->config().latent; }
  int PatchSize() const override { return net_->config().patch_px; }
  std::vector<std::vector<double>> Compute(const cv::Mat& image, std::span<const cv::Point> centres,
                                           int threads) const override {
    const PatchBytes p = ExtractPatchBytes(image, centres, PatchSize());
    const std::vector<float> z = net_->Encode(p, threads);
    std::vector<std::vector<double>> rows(centres.size());
    const int d = Dim();
    for (size_t i = 0; i < rows.size(); ++i) rows[i].assign(&z[i * d], &z[i * d] + d);
    return rows;
  }

 private:
  std::shared_ptr<const VaeNet> net_;
};

}  // namespace

std::unique_ptr<PatchFeatures> MakeVaeFeatures(std::shared_ptr<const VaeNet> net) {
  if (!net) throw std::invalid_argument("vae features: no network");
  return std::make_unique<VaeFeatures>(std::move(net));
}

std::unique_ptr<PatchFeatures> MakeVaeFeatures(const std::string& model_path) {
  auto loaded = LoadVaeModel(model_path);
  return MakeVaeFeatures(std::make_shared<const VaeNet>(std::move(loaded.first)));
}

cv::Mat ReconstructionFigure(const VaeNet& net, const PatchBytes& patches, int threads, int scale) {
  const PatchBytes rec = net.Reconstruct(patches, threads);
  const int s = net.config().patch_px, gap = 2, cell = s * scale + gap;
  const int n = static_cast<int>(patches.n);
  cv::Mat fig(2 * cell + gap, std::max(1, n) * cell + gap, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int row = 0; row < 2; ++row) {
    const PatchBytes& src = row == 0 ? patches : rec;
    for (int i = 0; i < n; ++i) {
      cv::Mat p(s, s, CV_8UC3);
      for (int v = 0; v < s; ++v)
        for (int u = 0; u < s; ++u)
          for (int ch = 0; ch < 3; ++ch)
            p.at<cv::Vec3b>(v, u)[2 - ch] = src.data[((size_t(i) * s + v) * s + u) * 3 + ch];
      cv::Mat big;
      cv::resize(p, big, {s * scale, s * scale}, 0, 0, cv::INTER_NEAREST);
      big.copyTo(fig(cv::Rect(gap + i * cell, gap + row * cell, s * scale, s * scale)));
    }
  }
  return fig;
}

}  // namespace lagr::perception
