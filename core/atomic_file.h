#pragma once
// Atomic outputs (the one home of write-then-rename): a file or a folder is built under a hidden
// temporary name beside its destination and renamed into place only when complete, so a reader,
// a crash or a kill never sees half an output. Errors throw IoError naming the destination.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace lagr::core {

/// An output could not be written; what() is "PATH: error: what went wrong".
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A hidden sibling of `dest` unique to this process and call: "<parent>/.<name><tag><pid>.<n>".
std::filesystem::path TempSibling(const std::filesystem::path& dest,
                                  std::string_view tag = ".tmp-");

/// Writes `bytes` to `path` through a temporary sibling and a rename; creates the parent folder.
/// On any failure the temporary file is removed, `path` is untouched and IoError is thrown.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view bytes);

/// The whole content of `path` as bytes; "" (and *ok false, when given) when it cannot be opened.
std::string ReadFileBytes(const std::filesystem::path& path, bool* ok = nullptr);

/// Renames the finished temporary `tmp` onto `dest` (replacing a file), removing `tmp` and
/// throwing IoError on failure. For writers that must produce the file themselves (libsndfile,
/// OpenCV) under a name from TempSibling.
void RenameIntoPlace(const std::filesystem::path& tmp, const std::filesystem::path& dest);

/// A folder built beside its destination and renamed into place by Commit(). Destroyed without
/// Commit() (an exception, an early return) it removes the temporary folder. An existing
/// destination is refused unless `replace`; it is then swapped out only at Commit().
class AtomicDir {
 public:
  AtomicDir(const std::filesystem::path& dest, bool replace);
  ~AtomicDir();
  AtomicDir(const AtomicDir&) = delete;
  AtomicDir& operator=(const AtomicDir&) = delete;
  /// The temporary folder to write into.
  const std::filesystem::path& path() const { return tmp_; }
  const std::filesystem::path& destination() const { return dest_; }
  /// Moves the folder into place (an existing destination is renamed aside first, then removed).
  void Commit();

 private:
  std::filesystem::path dest_, tmp_;
  bool committed_ = false;
};

}  // namespace lagr::core
