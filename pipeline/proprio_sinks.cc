#include "pipeline/proprio_sinks.h"

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "core/atomic_file.h"

namespace lagr::pipeline {
namespace {

class WavSink : public sensors::SignalSink {
 public:
  WavSink(std::unique_ptr<triallog::WavWriter> w, core::StageProfile* profile = nullptr,
          std::string within = "", const std::atomic<bool>* abort = nullptr)
      : w_(std::move(w)), profile_(profile), within_(std::move(within)), abort_(abort) {}
  void Write(const std::vector<float>& samples) override {
    if (abort_ && abort_->load())
      throw std::runtime_error("proprio synthesis: stopped, another part of the log failed");
    Timed([&] { w_->Write(samples); });
  }
  void Close() override {
    Timed([&] { w_->Close(); });
  }

 private:
  template <class F>
  void Timed(F&& f) {
    if (profile_)
      profile_->Time(kStage, f, within_);
    else
      f();
  }
  static inline const std::string kStage = "WAV writing";
  std::unique_ptr<triallog::WavWriter> w_;
  core::StageProfile* profile_;
  std::string within_;
  const std::atomic<bool>* abort_;
};

}  // namespace

sensors::SignalSinkFactory WavSinks(triallog::TrialLogWriter& w, core::StageProfile* profile,
                                    const std::string& within, const std::atomic<bool>* abort) {
  return [&w, profile, within, abort](const std::string& name,
                                      int rate_hz) -> std::unique_ptr<sensors::SignalSink> {
    return std::make_unique<WavSink>(w.OpenSignal(name, rate_hz), profile, within, abort);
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
