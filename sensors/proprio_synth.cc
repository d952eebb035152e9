#include "sensors/proprio_synth.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <thread>

#include "core/parallel.h"
#include "sensors/proprio_excitation.h"
#include "sensors/proprio_transducer.h"
#include "sensors/proprio_transfer.h"

namespace lagr::sensors {
namespace {

// The three layers.
using proprio::BlockTimeline;
using proprio::DelayStream;
using proprio::Excitation;
using proprio::FinishTransducer;
using proprio::InitMountPaths;
using proprio::kNumAirSources;
using proprio::MakeTransducers;
using proprio::MountState;
using proprio::SensorState;
using proprio::TransduceBlock;
using proprio::TransferBlock;
using proprio::TransferInputs;
using proprio::TransferParams;

/// One block: where its master samples fall in the timeline and (fast path) a copy of the
/// sources' signals, so that the next block's sources can be made while the paths and the
/// transducers work on this one.
struct Frame {
  Frame(const sim::Timeline& tl_in, size_t B)
      : tl(tl_in),
        t(B),
        lo(B),
        near(B),
        frac(B),
        bt{tl, lo, near, frac},
        amb(B),
        air(kNumAirSources, DelayStream(0)) {}
  Frame(const Frame&) = delete;
  Frame& operator=(const Frame&) = delete;
  /// Master samples [j0, j0 + n), sample 0 at robot time t0.
  void Place(int64_t j0_in, size_t n_in, double t0, double fm) {
    j0 = j0_in, n = n_in;
    const double last = static_cast<double>(tl.samples.size() - 1);
    for (size_t i = 0; i < n; ++i) {
      t[i] = t0 + (j0 + static_cast<int64_t>(i)) / fm;
      // Where each master sample falls in the timeline, computed once for every lookup.
      const double p = std::clamp(t[i] / tl.dt, 0.0, last);
      lo[i] = static_cast<size_t>(p);
      frac[i] = p - lo[i];
      // std::lround(p) of a non-negative p, without a library call.
      near[i] = lo[i] + (frac[i] >= 0.5 ? 1 : 0);
    }
  }
  /// Copies the sources' signals of this block: wheel w's (KeepWheel), the rest (KeepRest), or
  /// all (Keep).
  void KeepWheel(const TransferInputs& in, int w) {
    tex[w] = *in.tex[w], mesh[w] = *in.mesh[w];
    for (int src : {w == 0 ? proprio::kAirWheelL : proprio::kAirWheelR,
                    w == 0 ? proprio::kAirMotorL : proprio::kAirMotorR})
      air[src] = in.air_src[src];
  }
  void KeepRest(const TransferInputs& in) {
    bump_hf = in.bump_hf, bump_up_hf = in.bump_up_hf, axle_mallet = in.axle_mallet;
    gust = in.gust, gravity = in.gravity;
    for (int src : {proprio::kAirBumper, proprio::kAirMalletBumper, proprio::kAirMalletAxle})
      air[src] = in.air_src[src];
  }
  void Keep(const TransferInputs& in) { KeepWheel(in, 0), KeepWheel(in, 1), KeepRest(in); }
  TransferInputs Inputs() const {
    return TransferInputs{
        bt,      {&tex[0], &tex[1]}, {&mesh[0], &mesh[1]}, bump_hf, bump_up_hf, axle_mallet, gust,
        gravity, air.data()};
  }

  const sim::Timeline& tl;
  std::vector<double> t;
  std::vector<size_t> lo, near;
  std::vector<double> frac;
  const BlockTimeline bt;
  int64_t j0 = 0;
  size_t n = 0;
  std::vector<double> amb;  // the ambient sound, Pa
  std::vector<double> tex[2], mesh[2], bump_hf, bump_up_hf, axle_mallet, gust;
  std::vector<std::array<double, 3>> gravity;
  std::vector<DelayStream> air;
};

/// The state of one synthesis: mounts, sensors, sources and where the time went.
struct Synth {
  const SynthesisOptions& opt;
  const sim::Timeline& tl;
  double fm = 0, t0 = 0, t_end = 0;
  int64_t n_master = 0;
  size_t B = 0;
  std::vector<MountState> mounts;
  std::vector<SensorState> sensors;
  std::unique_ptr<Excitation> sources;
  TransferParams tp{};
  std::vector<double> mount_s;
  double ambient_s = 0;

  Synth(const scenarios::Scenario& sc, const scenarios::SuiteSpec& suite,
        const sim::Timeline& tl_in, const SignalSinkFactory& make_sink, const SynthesisOptions& o);
  int Workers() const {
    return std::max(
        1, std::min<int>(core::ResolveThreads(opt.threads), static_cast<int>(sensors.size())));
  }
  void Progress(const Frame& f) const {
    if (opt.progress) opt.progress(std::min(t_end, f.t[f.n - 1]) - t0, t_end - t0);
  }
  void Transfer(const TransferInputs& in, const std::vector<double>& amb, size_t n, size_t mi);
  void Transduce(const Frame& f, size_t si) {
    const MountState& m = mounts[sensors[si].mount];
    const bool last = f.j0 + static_cast<int64_t>(f.n) >= n_master;
    if (opt.path == SynthesisOptions::Path::kReference)
      proprio::TransduceBlockReference(sensors[si], m.a, m.grav, m.p, f.j0, f.n, last, t0, fm);
    else
      TransduceBlock(sensors[si], m.a, m.grav, m.p, f.j0, f.n, last, t0, fm);
  }
  void Reference();
  void Fast();
  void FastStep(core::WorkerPool& pool, const Frame& cur, Frame* next);
  ProprioResult Finish();
};

Synth::Synth(const scenarios::Scenario& sc, const scenarios::SuiteSpec& suite,
             const sim::Timeline& tl_in, const SignalSinkFactory& make_sink,
             const SynthesisOptions& o)
    : opt(o), tl(tl_in) {
  const auto& pm = sc.proprio;
  fm = pm.master_rate_hz;
  for (const auto& b : suite.boards)
    if (b.rate_hz > fm)
      throw std::runtime_error(
          "board '" + b.name + "' samples at " + scenarios::FormatNumber(b.rate_hz) +
          " Hz, above proprio.master_rate_hz = " + scenarios::FormatNumber(fm) + " Hz");
  if (tl.samples.empty()) throw std::runtime_error("empty timeline");
  t_end = tl.samples.back().t;
  const auto& veh = sc.vehicle;

  // Robot-time span every board records: sample 0 of a board is at board time 0.
  for (const auto& b : suite.boards)
    t0 = std::min(t0, -b.clock_offset_s / (1 + b.clock_drift_ppm * 1e-6));
  t0 -= 0.05;
  n_master = static_cast<int64_t>(std::ceil((t_end - t0) * fm)) + 1;
  B = static_cast<size_t>(std::lround(pm.block_s * fm));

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
  sensors = MakeTransducers(suite, fm, t_end, sc.seed, mount_index, make_sink);
  for (const auto& s : sensors)
    (s.air ? mounts[s.mount].any_air : mounts[s.mount].any_solid) = true;
  // Air paths and structural filters per mount.
  InitMountPaths(veh, pm, sc.trial.mallets, fm, sc.seed, B, &mounts);
  mount_s.assign(mounts.size(), 0.0);
  sources = std::make_unique<Excitation>(sc, tl, fm, t0, B);
  tp = sources->Params();
}

// Mount mi's signals of the block, with the diffuse ambient sound (the same field at every
// microphone) added to its pressure.
void Synth::Transfer(const TransferInputs& in, const std::vector<double>& amb, size_t n,
                     size_t mi) {
  const double c0 = proprio::CpuNow();
  MountState& m = mounts[mi];
  if (opt.path == SynthesisOptions::Path::kReference)
    proprio::TransferBlockReference(in, tp, n, &m);
  else
    TransferBlock(in, tp, n, &m);
  for (size_t i = 0; i < n; ++i) m.p[i] += amb[i];
  mount_s[mi] += proprio::CpuNow() - c0;
}

// Block by block: the sources, then the mounts' paths and then the transducers, each spread over
// the workers with a barrier between them.
void Synth::Reference() {
  Frame f(tl, B);
  // Workers take a fixed share of the items (mounts, then sensors) of each block; results are
  // thread-count independent because every mount and sensor owns its state and random streams.
  // Blocks are short: the pool keeps its threads across them.
  core::WorkerPool pool(Workers());
  for (int64_t j0 = 0; j0 < n_master; j0 += static_cast<int64_t>(B)) {
    f.Place(j0, static_cast<size_t>(std::min<int64_t>(B, n_master - j0)), t0, fm);
    sources->Block(f.bt, f.t, f.j0, f.n);
    const double c0 = proprio::CpuNow();
    sources->Ambient(f.n, f.amb.data());
    ambient_s += proprio::CpuNow() - c0;
    const TransferInputs inputs = sources->Inputs(f.bt);
    pool.Run(mounts.size(), [&](size_t mi) { Transfer(inputs, f.amb, f.n, mi); });
    pool.Run(sensors.size(), [&](size_t si) { Transduce(f, si); });
    Progress(f);
  }
}

// Pipelined: while the mounts and transducers work on block k (from its frame's copy of the
// sources), the sources make block k + 1; every task is claimed in index order by the next free
// worker, a transducer waiting for its mount. Each task writes only its own state, so the
// samples do not depend on the worker count or the interleaving.
void Synth::Fast() {
  Frame a(tl, B), b(tl, B);
  Frame *cur = &a, *next = &b;
  cur->Place(0, static_cast<size_t>(std::min<int64_t>(B, n_master)), t0, fm);
  sources->Block(cur->bt, cur->t, cur->j0, cur->n);
  sources->Ambient(cur->n, cur->amb.data());
  cur->Keep(sources->Inputs(cur->bt));
  core::WorkerPool pool(Workers());
  while (true) {
    const int64_t j1 = cur->j0 + static_cast<int64_t>(cur->n);
    const bool more = j1 < n_master;
    if (more) next->Place(j1, static_cast<size_t>(std::min<int64_t>(B, n_master - j1)), t0, fm);
    FastStep(pool, *cur, more ? next : nullptr);
    Progress(*cur);
    if (!more) break;
    std::swap(cur, next);
  }
}

// One step of Fast(): the paths and transducers of `cur` and the sources of `next` (if any).
void Synth::FastStep(core::WorkerPool& pool, const Frame& cur, Frame* next) {
  const size_t n_src = next ? 4 : 0, n_mount = mounts.size();
  if (next) sources->Begin(next->bt, next->t, next->j0, next->n);
  const TransferInputs inputs = cur.Inputs();
  std::vector<std::atomic<bool>> done(n_mount);
  for (auto& d : done) d.store(false);
  const size_t count = n_src + n_mount + sensors.size();
  std::vector<std::exception_ptr> errors(count);
  std::atomic<size_t> claim{0};
  auto task = [&](size_t i) {
    if (i < n_src) {
      // Each source task keeps a copy of its signals for the next step.
      if (i < 2) {
        sources->Wheel(static_cast<int>(i));
        return next->KeepWheel(sources->Inputs(next->bt), static_cast<int>(i));
      }
      if (i == 2) {
        sources->Rest();
        return next->KeepRest(sources->Inputs(next->bt));
      }
      const double c0 = proprio::CpuNow();
      sources->Ambient(next->n, next->amb.data());
      ambient_s += proprio::CpuNow() - c0;
    } else if (i < n_src + n_mount) {
      Transfer(inputs, cur.amb, cur.n, i - n_src);
    } else {
      const size_t si = i - n_src - n_mount;
      while (!done[sensors[si].mount].load(std::memory_order_acquire)) std::this_thread::yield();
      Transduce(cur, si);
    }
  };
  pool.Run(static_cast<size_t>(pool.Workers()), [&](size_t) {
    for (size_t i; (i = claim.fetch_add(1)) < count;) {
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
      // A mount is done (or failed): its transducers may go on.
      if (i >= n_src && i < n_src + n_mount) done[i - n_src].store(true, std::memory_order_release);
    }
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// The synthesis's stages into `profile`, within "proprio synthesis".
void Report(const Excitation::Times& ex, const Synth& s, core::StageProfile* profile) {
  const std::string in = "proprio synthesis";
  profile->Add("excitation: timeline events", ex.events, in);
  profile->Add("excitation: left wheel (texture, mesh, motor)", ex.wheels[0], in);
  profile->Add("excitation: right wheel (texture, mesh, motor)", ex.wheels[1], in);
  profile->Add("excitation: bumper (forces, scrape, mallet)", ex.bumper, in);
  profile->Add("excitation: rings, air streams, gravity, gusts", ex.finish, in);
  profile->Add("excitation: ambient sound", s.ambient_s, in);
  for (size_t i = 0; i < s.mounts.size(); ++i)
    profile->Add("transfer: mount " + s.mounts[i].name, s.mount_s[i], in);
  // Per sensor type and per board, in suite order of first appearance.
  std::vector<std::pair<std::string, double>> cond, res;
  auto add = [](std::vector<std::pair<std::string, double>>& v, const std::string& k, double t) {
    for (auto& e : v)
      if (e.first == k) return void(e.second += t);
    v.push_back({k, t});
  };
  double quant = 0, write = 0;
  for (const auto& x : s.sensors) {
    add(cond, "conditioning: " + x.type->name, x.times.conditioning);
    add(res, "resampling: board " + x.board->name, x.times.resampling);
    quant += x.times.quantisation;
    write += x.times.writing;
  }
  for (const auto& [k, v] : cond) profile->Add(k, v, in);
  for (const auto& [k, v] : res) profile->Add(k, v, in);
  profile->Add("quantisation (clip, dither)", quant, in);
  profile->Add("writing (the sinks)", write, in);
}

ProprioResult Synth::Finish() {
  ProprioResult res;
  res.master_samples = static_cast<double>(n_master);
  for (auto& s : sensors) {
    const double c0 = proprio::CpuNow();
    res.signals.push_back(FinishTransducer(s));
    s.times.writing += proprio::CpuNow() - c0;
  }
  if (opt.profile) Report(sources->times(), *this, opt.profile);
  return res;
}

}  // namespace

ProprioResult SynthesizeProprio(const scenarios::Scenario& sc, const scenarios::SuiteSpec& suite,
                                const sim::Timeline& tl, const SignalSinkFactory& make_sink,
                                const SynthesisOptions& options) {
  const double c0 = proprio::CpuNow();
  Synth s(sc, suite, tl, make_sink, options);
  if (options.profile)
    options.profile->Add("setup (filters, resampling tables, sinks)", proprio::CpuNow() - c0,
                         "proprio synthesis");
  if (options.path == SynthesisOptions::Path::kReference)
    s.Reference();
  else
    s.Fast();
  return s.Finish();
}

ProprioResult SynthesizeProprio(const scenarios::Scenario& sc, const scenarios::SuiteSpec& suite,
                                const sim::Timeline& tl, const SignalSinkFactory& make_sink,
                                int threads, const std::function<void(double, double)>& progress) {
  SynthesisOptions o;
  o.threads = threads;
  o.progress = progress;
  return SynthesizeProprio(sc, suite, tl, make_sink, o);
}

}  // namespace lagr::sensors
