#pragma once
// The TrialLog types and readers the perception core works on, named in its namespace. They
// have one owner, triallog/ (the format, its reader and writer); these are declarations of
// those, not copies.
#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"

namespace lagr::perception {

using triallog::BoardClock;
using triallog::BoardInfo;
using triallog::ExtractInterval;
using triallog::IntervalSamples;
using triallog::LoadSignal;
using triallog::MovingInterval;
using triallog::PoseSample;
using triallog::ProprioLog;
using triallog::ReadProprio;
using triallog::ReadTrialLog;
using triallog::ReadTrueClocks;
using triallog::SampleRange;
using triallog::SensorInfo;
using triallog::Signal;
using triallog::Stop;
using triallog::TimeLabel;
using triallog::TrialLog;
using triallog::TrialLogError;
using triallog::TrueClocks;

}  // namespace lagr::perception
