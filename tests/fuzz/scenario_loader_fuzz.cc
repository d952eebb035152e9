// libFuzzer target for the scenario loader: any input must either load or be rejected with a
// ConfigError; any other exception, a crash or a sanitizer report is a bug. An accepted input
// must also survive the write/read round trip unchanged (ToYaml -> LoadScenario -> ToYaml).
//
// Built as a libFuzzer binary with clang and -DLAGR_FUZZ=ON, and always linked into
// scenario_loader_replay, which feeds it a fixed corpus plus deterministic mutations.
#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "scenarios/scenario.h"

namespace {

// One scratch file per thread (the replay runs several), removed when the thread ends; in
// $TMPDIR, else /dev/shm (a RAM disk: the file is rewritten for every input), else /tmp.
class ScratchFile {
 public:
  ScratchFile() {
    const char* dir = std::getenv("TMPDIR");
    if (!dir || !*dir) dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    path_ = std::string(dir) + "/lagr_scenario_fuzz_XXXXXX";
    const int fd = mkstemp(path_.data());
    if (fd < 0) {
      std::perror("mkstemp");
      std::abort();
    }
    close(fd);
  }
  ~ScratchFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

const std::string& ScratchPath() {
  thread_local ScratchFile file;
  return file.path();
}

void WriteFile(const std::string& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::abort();
  }
}

[[noreturn]] void Bug(const char* what, const std::string& detail) {
  std::fprintf(stderr, "scenario_loader_fuzz: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using lagr::scenarios::ConfigError;
  const std::string& path = ScratchPath();
  WriteFile(path, reinterpret_cast<const char*>(data), size);
  std::string first;
  try {
    first = lagr::scenarios::ScenarioToYaml(lagr::scenarios::LoadScenario(path));
  } catch (const ConfigError& e) {
    // Rejected: every diagnostic must name the file, or the sensor-suite file it references.
    if (e.diagnostics().empty()) Bug("ConfigError without diagnostics", "");
    for (const auto& d : e.diagnostics())
      if (d.file != path && !std::filesystem::exists(d.file) &&
          d.message.rfind("cannot open file", 0) != 0)
        Bug("diagnostic names another file", d.ToString());
    return 0;
  } catch (const std::exception& e) {
    Bug("exception other than ConfigError", e.what());
  } catch (...) {
    Bug("non-standard exception", "");
  }
  // Accepted: the effective configuration must read back to itself.
  WriteFile(path, first.data(), first.size());
  try {
    const std::string second = lagr::scenarios::ScenarioToYaml(lagr::scenarios::LoadScenario(path));
    if (second != first) Bug("round trip changed the scenario", first + "\n---\n" + second);
  } catch (const std::exception& e) {
    Bug("written scenario does not load", first + "\n---\n" + e.what());
  }
  return 0;
}
