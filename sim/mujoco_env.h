#pragma once
// The one place MuJoCo is wrapped (DESIGN.md boundary 3). MuJoCo's default error handler calls
// exit(); we install our own, which turns a MuJoCo error into a MujocoError exception at the
// call site, and every warning MuJoCo raises while stepping is an error too.
#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace lagr::sim {

/// A MuJoCo error or warning, with MuJoCo's text.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Owns an mjModel and one mjData. The model is never modified after loading.
class MujocoEnv {
 public:
  /// Compiles MJCF text (held in memory, never written to disk). Throws MujocoError with the
  /// compiler's message.
  static std::unique_ptr<MujocoEnv> FromXml(const std::string& xml);
  ~MujocoEnv();
  MujocoEnv(const MujocoEnv&) = delete;
  MujocoEnv& operator=(const MujocoEnv&) = delete;

  const mjModel* model() const { return m_; }
  mjData* data() { return d_; }
  const mjData* data() const { return d_; }

  /// mj_step; throws MujocoError on a MuJoCo error or on any warning raised during the step.
  void Step();
  /// mj_forward with the same checks.
  void Forward();
  /// mj_rnePostConstraint (fills cacc and cfrc_ext), with the same checks.
  void ComputeAccelerations();

  /// Id of a named object; throws MujocoError when absent.
  int Id(mjtObj type, const std::string& name) const;

 private:
  MujocoEnv(mjModel* m, mjData* d) : m_(m), d_(d) {}
  template <class F>
  void Guarded(const char* what, F&& f);
  void CheckWarnings(const char* what);
  mjModel* m_;
  mjData* d_;
};

}  // namespace lagr::sim
