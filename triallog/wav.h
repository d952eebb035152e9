#pragma once
// The one wrapper of libsndfile (DESIGN.md boundary 3): mono WAV files, written block by block
// and read whole. The TrialLog's signals (proprio/<name>.wav) are 32-bit float WAVs without a
// PEAK chunk (it carries a time stamp, and the files must be byte-reproducible); tools' listening
// files are 16-bit PCM. Errors are "path: error: message".
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lagr::triallog {

enum class WavSamples { kFloat32, kPcm16 };

/// A mono WAV being written. Write() appends samples; Close() finishes the file and reports a
/// failure (the destructor closes silently). Throws std::runtime_error naming the path.
class WavWriter {
 public:
  /// `clip`: with kPcm16, samples beyond [-1, 1] saturate instead of wrapping around.
  WavWriter(const std::string& path, int rate_hz, WavSamples samples = WavSamples::kFloat32,
            bool clip = false);
  ~WavWriter();
  WavWriter(const WavWriter&) = delete;
  WavWriter& operator=(const WavWriter&) = delete;

  void Write(const float* x, size_t n);
  void Write(const std::vector<float>& x) { Write(x.data(), x.size()); }
  void Close();
  const std::string& path() const { return path_; }

 private:
  struct File;
  std::string path_;
  std::unique_ptr<File> f_;
};

/// The header of a WAV as libsndfile reads it, plus what its log says about a truncated file.
struct WavHeader {
  bool is_wav = false;        ///< RIFF WAV or WAVE_FORMAT_EXTENSIBLE
  unsigned major_format = 0;  ///< libsndfile's major format (for messages)
  bool is_float32 = false;    ///< samples are 32-bit IEEE float
  int channels = 0;
  int rate_hz = 0;
  int64_t frames = 0;
  /// A data chunk cut short: the samples its header promises (-1 when the file is complete).
  int64_t promised_frames = -1;
  int64_t held_frames = -1;  ///< and the samples the file holds then
};

/// A WAV opened for reading.
class WavReader {
 public:
  /// Throws std::runtime_error "path: error: cannot read WAV: ..." when libsndfile cannot open it.
  explicit WavReader(const std::string& path);
  ~WavReader();
  WavReader(const WavReader&) = delete;
  WavReader& operator=(const WavReader&) = delete;

  const WavHeader& header() const { return header_; }
  /// Reads every frame of a mono file; throws naming the path when fewer can be read.
  std::vector<float> ReadAll();

 private:
  struct File;
  std::string path_;
  std::unique_ptr<File> f_;
  WavHeader header_;
};

}  // namespace lagr::triallog
