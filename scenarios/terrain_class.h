#pragma once
// The terrain classes are part of the TrialLog format and live in triallog/terrain_class.h;
// these aliases keep the simulator's folders (scenarios/, scenes/, sim/, sensors/, pipeline/)
// spelling them scenarios::. No second definition: perception/ and triallog/ use triallog::.
#include "triallog/terrain_class.h"

namespace lagr::scenarios {
using triallog::AllClassNames;
using triallog::ClassColorBgr;
using triallog::ClassName;
using triallog::ClassOfColorBgr;
using triallog::IsGround;
using triallog::IsHardAboveGround;
using triallog::kAllClasses;
using triallog::kNoClassBgr;
using triallog::kNumClasses;
using triallog::ParseClass;
using triallog::TerrainClass;
}  // namespace lagr::scenarios
