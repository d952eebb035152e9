#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace lagr::core {
namespace fs = std::filesystem;

namespace {
[[noreturn]] void Fail(const fs::path& dest, const std::string& what) {
  throw IoError(dest.string() + ": error: " + what);
}
}  // namespace

fs::path TempSibling(const fs::path& dest, std::string_view tag) {
  static std::atomic<uint64_t> counter{0};
  std::string n(".");
  n += dest.filename().string();
  n += tag;
  n += std::to_string(::getpid());
  n += '.';
  n += std::to_string(counter++);
  return dest.parent_path() / n;
}

void RenameIntoPlace(const fs::path& tmp, const fs::path& dest) {
  std::error_code ec;
  fs::rename(tmp, dest, ec);
  if (ec) {
    std::error_code ec2;
    fs::remove(tmp, ec2);
    Fail(dest, "cannot rename " + tmp.filename().string() + " into place: " + ec.message());
  }
}

void WriteFileAtomic(const fs::path& path, std::string_view bytes) {
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) Fail(path, "cannot create the folder: " + ec.message());
  }
  const fs::path tmp = TempSibling(path, ".tmp-");
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) Fail(path, "cannot create " + tmp.filename().string() + ": " + std::strerror(errno));
  const bool ok =
      std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() && std::fflush(f) == 0;
  const int err = errno;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    fs::remove(tmp, ec);
    Fail(path, std::string("write failed: ") + std::strerror(err));
  }
  RenameIntoPlace(tmp, path);
}

AtomicDir::AtomicDir(const fs::path& dest, bool replace)
    : dest_(fs::absolute(dest).lexically_normal()) {
  if (dest_.filename().empty()) dest_ = dest_.parent_path();
  if (fs::exists(dest_) && !replace) Fail(dest, "already exists (pass --force to replace it)");
  std::error_code ec;
  fs::create_directories(dest_.parent_path(), ec);
  if (ec) Fail(dest, "cannot create the parent folder: " + ec.message());
  tmp_ = TempSibling(dest_, ".tmp-");
  fs::remove_all(tmp_, ec);
  fs::create_directories(tmp_, ec);
  if (ec) Fail(dest, "cannot create " + tmp_.string() + ": " + ec.message());
}

AtomicDir::~AtomicDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

void AtomicDir::Commit() {
  std::error_code ec;
  if (fs::exists(dest_)) {
    const fs::path old = TempSibling(dest_, ".old-");
    fs::rename(dest_, old, ec);
    if (ec) Fail(dest_, "cannot move the existing folder aside: " + ec.message());
    fs::rename(tmp_, dest_, ec);
    if (ec) {
      std::error_code ec2;
      fs::rename(old, dest_, ec2);
      Fail(dest_, "cannot rename the new folder into place: " + ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(tmp_, dest_, ec);
    if (ec) Fail(dest_, "cannot rename the new folder into place: " + ec.message());
  }
  committed_ = true;
}

std::string ReadFileBytes(const std::filesystem::path& path, bool* ok) {
  std::ifstream in(path, std::ios::binary);
  if (ok) *ok = static_cast<bool>(in);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace lagr::core
