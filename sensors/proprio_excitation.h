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

  /// The sources of master samples [j0, j0 + n) at robot times t_block (positions `bt`).
  void Block(const BlockTimeline& bt, const std::vector<double>& t_block, int64_t j0, size_t n);
  /// The last block's signals, for the transfer paths (valid until the next Block()).
  TransferInputs Inputs(const BlockTimeline& bt) const;
  TransferParams Params() const;
  /// The ground class under wheel w (0 left, 1 right) that the last block's rolling texture
  /// used, per master sample: the scene's class map at the wheel's contact point.
  const std::vector<uint8_t>& WheelClasses(int w) const;
  /// The next sample of the diffuse ambient sound, the same field at every microphone, Pa.
  double AmbientStep();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace lagr::sensors::proprio
