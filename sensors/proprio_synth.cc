#include "sensors/proprio_synth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "core/dsp.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "sensors/proprio_excitation.h"
#include "sensors/proprio_transducer.h"
#include "sensors/proprio_transfer.h"

namespace lagr::sensors {
namespace {

// The three layers.
using proprio::BlockTimeline;
using proprio::Excitation;
using proprio::FinishTransducer;
using proprio::InitMountPaths;
using proprio::MakeTransducers;
using proprio::MountState;
using proprio::SensorState;
using proprio::TransduceBlock;
using proprio::TransferBlock;
using proprio::TransferInputs;
using proprio::TransferParams;

/// Positions in the timeline of arbitrary robot times (clamped to its span).
struct TimelineView {
  const sim::Timeline& tl;
  double Pos(double t) const {
    const double p = t / tl.dt;
    return std::clamp(p, 0.0, static_cast<double>(tl.samples.size() - 1));
  }
};

}  // namespace

ProprioResult SynthesizeProprio(const scenarios::Scenario& sc, const scenarios::SuiteSpec& suite,
                                const sim::Timeline& tl, const SignalSinkFactory& make_sink,
                                int threads, const std::function<void(double, double)>& progress) {
  const auto& pm = sc.proprio;
  const double fm = pm.master_rate_hz;
  for (const auto& b : suite.boards)
    if (b.rate_hz > fm)
      throw std::runtime_error(
          "board '" + b.name + "' samples at " + scenarios::FormatNumber(b.rate_hz) +
          " Hz, above proprio.master_rate_hz = " + scenarios::FormatNumber(fm) + " Hz");
  if (tl.samples.empty()) throw std::runtime_error("empty timeline");
  const TimelineView tv{tl};
  const double t_end = tl.samples.back().t;
  const auto& veh = sc.vehicle;
  const uint64_t seed = sc.seed;

  // Robot-time span every board records: sample 0 of a board is at board time 0.
  double t0 = 0;
  for (const auto& b : suite.boards)
    t0 = std::min(t0, -b.clock_offset_s / (1 + b.clock_drift_ppm * 1e-6));
  t0 -= 0.05;
  const int64_t n_master = static_cast<int64_t>(std::ceil((t_end - t0) * fm)) + 1;
  const size_t B = static_cast<size_t>(std::lround(pm.block_s * fm));

  // ---- Mounts ----
  std::vector<MountState> mounts;
  auto mount_index = [&](const std::string& name) {
    for (size_t i = 0; i < mounts.size(); ++i)
      if (mounts[i].name == name) return static_cast<int>(i);
    for (const auto& m : veh.mounts) {
      if (m.name != name) continue;
      MountState ms;
      ms.name = m.name;
      ms.structure = m.structure;
      ms.axle = m.structure == "axle";
      ms.side = m.body == "axle_right" ? 1 : 0;
      ms.pos = m.pos_m;
      mounts.push_back(std::move(ms));
      return static_cast<int>(mounts.size() - 1);
    }
    throw std::runtime_error("suite names an unknown mount site '" + name + "'");
  };

  // ---- Sensors ----
  std::vector<SensorState> sensors =
      MakeTransducers(suite, fm, t_end, seed, mount_index, make_sink);

  for (const auto& s : sensors)
    (s.air ? mounts[s.mount].any_air : mounts[s.mount].any_solid) = true;

  // Air paths and structural filters per mount.
  InitMountPaths(veh, pm, sc.trial.mallets, fm, seed, B, &mounts);

  // ---- Sources ----
  Excitation sources(sc, tl, fm, t0, B);
  const TransferParams tp = sources.Params();

  const int nthreads =
      std::max(1, std::min<int>(core::ResolveThreads(threads), static_cast<int>(sensors.size())));
  std::vector<double> t_block(B);
  std::vector<size_t> tl_lo(B), tl_near(B);
  std::vector<double> tl_frac(B);
  const BlockTimeline bt{tl, tl_lo, tl_near, tl_frac};

  // Workers take a fixed share of the items (mounts, then sensors) of each block; results are
  // thread-count independent because every mount and sensor owns its state and random streams.
  // Blocks are short: the pool keeps its threads across them.
  core::WorkerPool pool(nthreads);

  for (int64_t j0 = 0; j0 < n_master; j0 += static_cast<int64_t>(B)) {
    const size_t n = static_cast<size_t>(std::min<int64_t>(B, n_master - j0));
    for (size_t i = 0; i < n; ++i) {
      t_block[i] = t0 + (j0 + static_cast<int64_t>(i)) / fm;
      // Where each master sample falls in the timeline, computed once for every lookup.
      const double p = tv.Pos(t_block[i]);
      tl_lo[i] = static_cast<size_t>(p);
      tl_frac[i] = p - tl_lo[i];
      tl_near[i] = static_cast<size_t>(std::lround(p));
    }
    sources.Block(bt, t_block, j0, n);

    // ---- Mount signals (in parallel: each mount owns its filters) ----
    const TransferInputs inputs = sources.Inputs(bt);
    pool.Run(mounts.size(), [&](size_t mi) { TransferBlock(inputs, tp, n, &mounts[mi]); });
    // Diffuse ambient sound, the same field at every microphone.
    for (size_t i = 0; i < n; ++i) {
      const double amb = sources.AmbientStep();
      for (auto& m : mounts) m.p[i] += amb;
    }

    const bool last = j0 + static_cast<int64_t>(n) >= n_master;
    pool.Run(sensors.size(), [&](size_t si) {
      const MountState& m = mounts[sensors[si].mount];
      TransduceBlock(sensors[si], m.a, m.grav, m.p, j0, n, last, t0, fm);
    });
    if (progress) progress(std::min(t_end, t_block[n - 1]) - t0, t_end - t0);
  }

  ProprioResult res;
  res.master_samples = static_cast<double>(n_master);
  for (auto& s : sensors) res.signals.push_back(FinishTransducer(s));
  return res;
}

}  // namespace lagr::sensors
