// Replays inputs through the scenario-loader fuzz target without libFuzzer, so that every build
// (any compiler, no sanitizer runtime needed) exercises it as a plain ctest test:
//   scenario_loader_replay [--mutations N] [--seed S] [--ext .yaml] PATH...
// Every regular file in each PATH (a file, or a directory: not recursive, and only names ending
// in the --ext suffix when one is given) is fed as is, then N
// deterministic mutations of it (byte flips, truncations, insertions, deletions, duplicated
// spans, interesting tokens). A bug aborts inside LLVMFuzzerTestOneInput; the input that did it
// is then saved as scenario_loader_replay.crash in the working directory.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/rng.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

namespace fs = std::filesystem;

// Tokens that tend to reach the loader's special cases.
// clang-format off
constexpr const char* kTokens[] = {
    ":", " ", "\n", "\t", "-", "- ", "[", "]", "{", "}", ",", "#", "&a", "*a", "!!str ", "~",
    "'", "\"", "---\n", "...\n", "? ", "|", ">", "\\", "\0", ".nan", "-.inf", "1e400", "-0",
    "0x10", "99999999999999999999", "18446744073709551616", "class", "locale", "ground",
    "above_ground", "length_m", "bramble", "grass", "treeBig", "mounts", "pos_m", "seed"};
// clang-format on

std::string Mutate(const std::string& in, lagr::core::Rng& rng) {
  std::string s = in;
  const int edits = 1 + static_cast<int>(rng.Below(4));
  for (int e = 0; e < edits; ++e) {
    const uint64_t pos = s.empty() ? 0 : rng.Below(s.size() + 1);
    switch (rng.Below(7)) {
      case 0:  // flip one bit
        if (!s.empty()) s[pos % s.size()] ^= static_cast<char>(1u << rng.Below(8));
        break;
      case 1:  // random byte
        if (!s.empty()) s[pos % s.size()] = static_cast<char>(rng.Below(256));
        break;
      case 2:  // truncate
        s.resize(pos);
        break;
      case 3: {  // insert a token
        const char* t = kTokens[rng.Below(std::size(kTokens))];
        s.insert(pos, std::string(t, *t ? std::char_traits<char>::length(t) : 1));
        break;
      }
      case 4:  // delete a span
        s.erase(pos, 1 + rng.Below(8));
        break;
      case 5: {  // duplicate a span (repeats lines, keys, brackets)
        if (s.empty()) break;
        const uint64_t from = rng.Below(s.size());
        const std::string span = s.substr(from, 1 + rng.Below(24));
        s.insert(pos, span);
        break;
      }
      default:  // insert a random printable byte
        s.insert(pos, 1, static_cast<char>(32 + rng.Below(95)));
        break;
    }
  }
  return s;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The input being fed by this thread, for the abort handler (which runs on the aborting thread).
thread_local const std::string* g_current = nullptr;
thread_local char g_where[512] = "";

extern "C" void SaveCrashInput(int) {
  // Only async-signal-safe calls here.
  const char kName[] = "scenario_loader_replay.crash";
  const int fd = open(kName, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0 && g_current) {
    ssize_t ignored = write(fd, g_current->data(), g_current->size());
    (void)ignored;
    close(fd);
  }
  ssize_t ignored = write(2, g_where, std::char_traits<char>::length(g_where));
  ignored = write(2, "; input saved as scenario_loader_replay.crash\n", 47);
  (void)ignored;
  std::signal(SIGABRT, SIG_DFL);
  std::abort();
}

void Feed(const std::string& s, const fs::path& file, int mutation) {
  g_current = &s;
  std::snprintf(g_where, sizeof g_where, "failed on %s, mutation %d", file.c_str(), mutation);
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(s.data()), s.size());
  g_current = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  int mutations = 2000;
  uint64_t seed = 20240601;
  std::string ext;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mutations" && i + 1 < argc) {
      mutations = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--ext" && i + 1 < argc) {
      ext = argv[++i];
    } else if (fs::is_directory(a)) {
      std::vector<fs::path> in_dir;
      for (const auto& e : fs::directory_iterator(a))
        if (e.is_regular_file() && (ext.empty() || e.path().extension() == ext))
          in_dir.push_back(e.path());
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (fs::is_regular_file(a)) {
      files.emplace_back(a);
    } else if (!fs::exists(a)) {
      std::fprintf(stderr, "note: %s does not exist; skipped\n", a.c_str());
    }
  }
  if (files.empty()) {
    std::fprintf(stderr,
                 "usage: %s [--mutations N] [--seed S] [--ext .yaml] PATH...\n(no input files)\n",
                 argv[0]);
    return 2;
  }
  std::signal(SIGABRT, SaveCrashInput);
  // Files are shared out over the cores; each file's mutations depend only on the file name and
  // the seed, so the inputs are the same whatever the number of threads.
  std::atomic<size_t> next{0};
  std::atomic<long> runs{0};
  auto worker = [&] {
    for (size_t f = next++; f < files.size(); f = next++) {
      const std::string original = ReadFile(files[f]);
      Feed(original, files[f], -1);
      lagr::core::Rng rng(seed, files[f].filename().string(), 0);
      for (int m = 0; m < mutations; ++m) Feed(Mutate(original, rng), files[f], m);
      runs += 1 + mutations;
    }
  };
  const unsigned n_threads =
      std::max(1u, std::min<unsigned>(std::thread::hardware_concurrency(), files.size()));
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < n_threads; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  std::printf("scenario_loader_replay: %zu files, %ld inputs, %u threads, no failures\n",
              files.size(), runs.load(), n_threads);
  return 0;
}
