#include "sim/mujoco_env.h"

#include <csetjmp>
#include <cstring>
#include <mutex>
#include <vector>

namespace lagr::sim {
namespace {

// MuJoCo's error callback must not return. It jumps back to the guarded call that was running
// on this thread (only C frames lie between), which then throws.
thread_local std::jmp_buf* g_jump = nullptr;
thread_local char g_error[1024];
thread_local char g_warning[1024];

void OnError(const char* msg) {
  std::strncpy(g_error, msg, sizeof(g_error) - 1);
  g_error[sizeof(g_error) - 1] = 0;
  if (g_jump) std::longjmp(*g_jump, 1);
  // Outside a guarded call there is nowhere safe to go.
  std::abort();
}

void OnWarning(const char* msg) {
  std::strncpy(g_warning, msg, sizeof(g_warning) - 1);
  g_warning[sizeof(g_warning) - 1] = 0;
}

void InstallHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnError;
    mju_user_warning = OnWarning;
  });
}

}  // namespace

template <class F>
void MujocoEnv::Guarded(const char* what, F&& f) {
  std::jmp_buf buf;
  std::jmp_buf* saved = g_jump;
  g_warning[0] = 0;
  if (setjmp(buf) == 0) {
    g_jump = &buf;
    f();
    g_jump = saved;
  } else {
    g_jump = saved;
    throw MujocoError(std::string("MuJoCo error in ") + what + ": " + g_error);
  }
  if (g_warning[0]) throw MujocoError(std::string("MuJoCo warning in ") + what + ": " + g_warning);
  CheckWarnings(what);
}

void MujocoEnv::CheckWarnings(const char* what) {
  static const char* kNames[mjNWARNING] = {"inertia",
                                           "contact buffer full",
                                           "constraint buffer full",
                                           "variable buffer full",
                                           "bad qpos",
                                           "bad qvel",
                                           "bad qacc",
                                           "bad ctrl"};
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d_->warning[i].number > 0) {
      throw MujocoError(std::string("MuJoCo warning in ") + what + ": " + kNames[i] + " (at time " +
                        std::to_string(d_->time) + " s, info " +
                        std::to_string(d_->warning[i].lastinfo) + ")");
    }
  }
}

std::unique_ptr<MujocoEnv> MujocoEnv::FromXml(const std::string& xml) { return FromXml(xml, {}); }

std::unique_ptr<MujocoEnv> MujocoEnv::FromXml(
    const std::string& xml, const std::vector<std::pair<std::string, std::string>>& assets) {
  InstallHandlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kName = "lagr_world.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0)
    throw MujocoError("MuJoCo: cannot create the in-memory model file");
  const int idx = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  for (const auto& [name, bytes] : assets) {
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(bytes.size())) != 0) {
      mj_deleteVFS(vfs.get());
      throw MujocoError("MuJoCo: cannot create the in-memory asset file '" + name + "'");
    }
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name.c_str())], bytes.data(), bytes.size());
  }
  char err[2048] = "";
  mjModel* m = nullptr;
  {
    std::jmp_buf buf;
    std::jmp_buf* saved = g_jump;
    if (setjmp(buf) == 0) {
      g_jump = &buf;
      m = mj_loadXML(kName, vfs.get(), err, sizeof(err));
      g_jump = saved;
    } else {
      g_jump = saved;
      mj_deleteVFS(vfs.get());
      throw MujocoError(std::string("MuJoCo error while compiling the model: ") + g_error);
    }
  }
  mj_deleteVFS(vfs.get());
  if (!m) throw MujocoError(std::string("MuJoCo could not compile the model: ") + err);
  mjData* d = mj_makeData(m);
  if (!d) {
    mj_deleteModel(m);
    throw MujocoError("MuJoCo: mj_makeData failed");
  }
  return std::unique_ptr<MujocoEnv>(new MujocoEnv(m, d));
}

MujocoEnv::~MujocoEnv() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

void MujocoEnv::Step() {
  Guarded("mj_step", [&] { mj_step(m_, d_); });
}
void MujocoEnv::Forward() {
  Guarded("mj_forward", [&] { mj_forward(m_, d_); });
}
void MujocoEnv::ComputeAccelerations() {
  Guarded("mj_rnePostConstraint", [&] { mj_rnePostConstraint(m_, d_); });
}

void MujocoEnv::RayCastMuJoCo(const double* pnt, const double* vec, size_t n, double* dist,
                              int* geom) {
  Guarded("mj_ray", [&] {
    for (size_t i = 0; i < n; ++i)
      dist[i] = mj_ray(m_, d_, pnt + 3 * i, vec + 3 * i, nullptr, 1, -1, geom + i);
  });
}

int MujocoEnv::Id(mjtObj type, const std::string& name) const {
  const int id = mj_name2id(m_, type, name.c_str());
  if (id < 0) throw MujocoError("MuJoCo model has no object named '" + name + "'");
  return id;
}

}  // namespace lagr::sim
