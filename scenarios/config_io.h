#pragma once
// The strict config reader lives in core/config_io.h (it serves perception/'s experiment-suite
// language too); the simulator's configuration language spells its names scenarios::.
#include "core/config_io.h"
#include "core/format.h"
#include "core/geometry.h"
#include "scenarios/terrain_class.h"

namespace lagr::scenarios {
using Vec2 = std::array<double, 2>;  ///< the scenario language's 2-D points (m)
using core::AtLeast;
using core::Between;
using core::ConfigError;
using core::Diagnostic;
using core::FormatNumber;
using core::LoadConfigFile;
using core::LoadYamlFile;
using core::Meta;
using core::NonNegative;
using core::Positive;
using core::Range;
using core::SchemaWriter;
using core::SortedByPosition;
using core::ToYaml;
using core::Vec3;
using core::YamlReader;
using core::YamlWriter;
}  // namespace lagr::scenarios
