#pragma once
// The running program's own file: its path (for re-executing itself, e.g. the sweep's children)
// and an identity that changes whenever it is rebuilt (for caches and markers that must not
// outlive the simulator that wrote them: the locale cache, the sweep's point hashes).
#include <string>

namespace lagr::core {

/// The absolute path of /proc/self/exe; "" when it cannot be read.
std::string ExecutablePath();

/// "path:size:mtime" of the running executable ("unknown" when it cannot be read): the same
/// for every process of one build, different after the binary is rebuilt or moved.
std::string ExecutableIdentity();

}  // namespace lagr::core
