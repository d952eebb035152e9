#pragma once
// Layer 1 of the proprioceptive synthesis (sensors/proprio_synth.h): the sources at each contact,
// block by block from the state timeline: rolling texture under each wheel (class-specific
// spectrum, compliant cushioning on grass, leaf crackle, grit and pavement joints as decaying
// modal events), drivetrain gear-mesh lines tied to each wheel's angle, bumper forces, stem
// scrape/rustle noise, contact clicks, snaps and entanglement creaks from the timeline's events,
// bush twig cracks, the mallet bangs, ambient sound and wind gusts.
#include <cstdint>
#include <memory>
#include <vector>

#include "scenarios/scenario.h"
#include "sensors/proprio_transfer.h"
#include "sim/timeline.h"

namespace lagr::sensors::proprio {

class Excitation {
 public:
  /// Sources of `sc` over timeline `tl` at master rate fm; master sample 0 is at robot time t0;
  /// blocks have at most B samples.
  Excitation(const scenarios::Scenario& sc, const sim::Timeline& tl, double fm, double t0,
             size_t B);
  ~Excitation();
  Excitation(const Excitation&) = delete;
  Excitation& operator=(const Excitation&) = delete;

  /// The sources of master samples [j0, j0 + n) at robot times t_block (positions `bt`):
  /// Begin(), then Wheel(0), Wheel(1) and Rest() in any order or at once (each writes its own
  /// sources' state and streams; `bt` and `t_block` must live until they are done).
  void Block(const BlockTimeline& bt, const std::vector<double>& t_block, int64_t j0, size_t n);
  void Begin(const BlockTimeline& bt, const std::vector<double>& t_block, int64_t j0, size_t n);
  /// Wheel w's rolling texture, its events, gear mesh and motor noise, and their sound streams.
  void Wheel(int w);
  /// The timeline's events, the bumper's forces and sound, the rendered rings, gravity, gusts.
  void Rest();
  /// The last block's signals, for the transfer paths (valid until the next Block()).
  TransferInputs Inputs(const BlockTimeline& bt) const;
  TransferParams Params() const;
  /// The ground class under wheel w (0 left, 1 right) that the last block's rolling texture
  /// used, per master sample: the scene's class map at the wheel's contact point.
  const std::vector<uint8_t>& WheelClasses(int w) const;
  /// The next sample of the diffuse ambient sound, the same field at every microphone, Pa.
  double AmbientStep();
  /// The next n samples of the ambient sound into out (its own stream: may run alongside the
  /// other sources).
  void Ambient(size_t n, double* out);

  /// Wall-clock seconds spent on each group of sources, summed over blocks (for the profile).
  struct Times {
    double events = 0, wheels[2] = {0, 0}, bumper = 0, finish = 0;
  };
  const Times& times() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace lagr::sensors::proprio
