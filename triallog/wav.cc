#include "triallog/wav.h"

#include <sndfile.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace lagr::triallog {

struct WavWriter::File {
  SNDFILE* sf = nullptr;
};

WavWriter::WavWriter(const std::string& path, int rate_hz, WavSamples samples, bool clip)
    : path_(path), f_(std::make_unique<File>()) {
  SF_INFO info{};
  info.samplerate = rate_hz;
  info.channels = 1;
  info.format =
      SF_FORMAT_WAV | (samples == WavSamples::kFloat32 ? SF_FORMAT_FLOAT : SF_FORMAT_PCM_16);
  f_->sf = sf_open(path.c_str(), SFM_WRITE, &info);
  if (!f_->sf)
    throw std::runtime_error(path + ": error: cannot write WAV: " + sf_strerror(nullptr));
  // No PEAK chunk: it carries a time stamp, and the files must be byte-reproducible.
  sf_command(f_->sf, SFC_SET_ADD_PEAK_CHUNK, nullptr, SF_FALSE);
  if (clip) sf_command(f_->sf, SFC_SET_CLIPPING, nullptr, SF_TRUE);
}

WavWriter::~WavWriter() {
  if (f_->sf) sf_close(f_->sf);
}

void WavWriter::Write(const float* x, size_t n) {
  if (n == 0) return;
  if (!f_->sf) throw std::runtime_error(path_ + ": error: WAV written after Close()");
  const auto count = static_cast<sf_count_t>(n);
  if (sf_writef_float(f_->sf, x, count) != count)
    throw std::runtime_error(path_ + ": error: cannot write WAV: " + sf_strerror(f_->sf));
}

void WavWriter::Close() {
  if (!f_->sf) return;
  SNDFILE* sf = f_->sf;
  f_->sf = nullptr;
  if (sf_close(sf) != 0) throw std::runtime_error(path_ + ": error: cannot close WAV");
}

struct WavReader::File {
  SNDFILE* sf = nullptr;
};

WavReader::WavReader(const std::string& path) : path_(path), f_(std::make_unique<File>()) {
  SF_INFO info{};
  f_->sf = sf_open(path.c_str(), SFM_READ, &info);
  if (!f_->sf) throw std::runtime_error(path + ": error: cannot read WAV: " + sf_strerror(nullptr));
  const int major = info.format & SF_FORMAT_TYPEMASK, sub = info.format & SF_FORMAT_SUBMASK;
  header_.is_wav = major == SF_FORMAT_WAV || major == SF_FORMAT_WAVEX;
  header_.major_format = static_cast<unsigned>(major);
  header_.is_float32 = sub == SF_FORMAT_FLOAT;
  header_.channels = info.channels;
  header_.rate_hz = info.samplerate;
  header_.frames = info.frames;
  // libsndfile accepts a WAV cut short and reads what is there; its log says so.
  char log[8192] = {0};
  sf_command(f_->sf, SFC_GET_LOG_INFO, log, sizeof log);
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    long long promised = 0, held = 0;
    if (std::sscanf(line.c_str(), "data : %lld (should be %lld)", &promised, &held) == 2) {
      const long long frame = static_cast<long long>(sizeof(float)) * std::max(1, info.channels);
      header_.promised_frames = promised / frame;
      header_.held_frames = held / frame;
      break;
    }
  }
}

WavReader::~WavReader() {
  if (f_->sf) sf_close(f_->sf);
}

std::vector<float> WavReader::ReadAll() {
  std::vector<float> x(static_cast<size_t>(header_.frames) * std::max(1, header_.channels));
  const sf_count_t got = sf_readf_float(f_->sf, x.data(), header_.frames);
  if (got != header_.frames)
    throw std::runtime_error(path_ + ": error: read " + std::to_string(got) + " of " +
                             std::to_string(header_.frames) + " samples: " + sf_strerror(f_->sf));
  return x;
}

}  // namespace lagr::triallog
