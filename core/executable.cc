#include "core/executable.h"

#include <sys/stat.h>
#include <unistd.h>

namespace lagr::core {

std::string ExecutablePath() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return "";
  buf[n] = 0;
  return buf;
}

std::string ExecutableIdentity() {
  const std::string path = ExecutablePath();
  if (path.empty()) return "unknown";
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return path;
  return path + ":" + std::to_string(st.st_size) + ":" + std::to_string(st.st_mtim.tv_sec) + "." +
         std::to_string(st.st_mtim.tv_nsec);
}

}  // namespace lagr::core
