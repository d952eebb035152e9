#include "pipeline/proprio_sinks.h"

#include <filesystem>
#include <memory>

#include "core/atomic_file.h"

namespace lagr::pipeline {
namespace {

class WavSink : public sensors::SignalSink {
 public:
  explicit WavSink(std::unique_ptr<triallog::WavWriter> w) : w_(std::move(w)) {}
  void Write(const std::vector<float>& samples) override { w_->Write(samples); }
  void Close() override { w_->Close(); }

 private:
  std::unique_ptr<triallog::WavWriter> w_;
};

}  // namespace

sensors::SignalSinkFactory WavSinks(triallog::TrialLogWriter& w) {
  return [&w](const std::string& name, int rate_hz) -> std::unique_ptr<sensors::SignalSink> {
    return std::make_unique<WavSink>(w.OpenSignal(name, rate_hz));
  };
}

sensors::SignalSinkFactory WavSinks(const std::string& dir) {
  return [dir](const std::string& name, int rate_hz) -> std::unique_ptr<sensors::SignalSink> {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw core::IoError(dir + ": error: cannot create the folder: " + ec.message());
    const std::string path = (std::filesystem::path(dir) / (name + ".wav")).string();
    return std::make_unique<WavSink>(std::make_unique<triallog::WavWriter>(path, rate_hz));
  };
}

}  // namespace lagr::pipeline
