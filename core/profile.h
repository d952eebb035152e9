#pragma once
// Where the wall-clock time of a piece of work goes, stage by stage: the one home for per-stage
// profiles (simulate's table, the whole-trial benchmark). Stages keep the order in which they
// were first seen; time added from several threads is summed (Add is thread-safe), so a stage
// that runs inside a parallel one is reported as "within" it and not counted twice in the total.
#include <chrono>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace lagr::core {

class StageProfile {
 public:
  struct Stage {
    std::string name;
    double seconds = 0;  ///< wall-clock time (summed over threads for a `within` stage)
    long calls = 0;
    std::string within;  ///< the stage this one runs inside ("" for a top-level stage)
  };
  StageProfile() = default;
  StageProfile(const StageProfile& o) : stages_(o.Stages()) {}
  StageProfile& operator=(const StageProfile& o) {
    if (this != &o) {
      auto s = o.Stages();
      std::lock_guard<std::mutex> lock(mu_);
      stages_ = std::move(s);
    }
    return *this;
  }
  /// Adds `seconds` to `stage` (created on first use, as a part of `within` when given).
  void Add(const std::string& stage, double seconds, const std::string& within = "");
  /// Runs fn() and adds its wall-clock time to `stage`; returns fn's result.
  template <class F>
  decltype(auto) Time(const std::string& stage, F&& fn, const std::string& within = "") {
    struct Scope {
      StageProfile& p;
      const std::string& s;
      const std::string& w;
      std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
      ~Scope() {
        p.Add(s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), w);
      }
    } scope{*this, stage, within};
    return fn();
  }
  std::vector<Stage> Stages() const;
  /// Sum of the top-level stages, s.
  double TopLevelSeconds() const;
  /// A Markdown table: stage, seconds, share of `total_s` (the top-level stages and, when
  /// total_s exceeds them, an "other" row), and `reference_s / seconds` (e.g. x real time) when
  /// reference_s > 0. Stages within another are indented under it with their share of it.
  std::string Table(double total_s, double reference_s = 0,
                    const std::string& reference_name = "x real time") const;

 private:
  mutable std::mutex mu_;
  std::vector<Stage> stages_;
};

}  // namespace lagr::core
