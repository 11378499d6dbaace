#pragma once

#include <memory>
#include <optional>
#include <string>

#include "entropy_explorer/core/exploration/entropy_gain_selector.h"
#include "entropy_explorer/core/exploration/entropy_goal_selector.h"
#include "entropy_explorer/core/exploration/frontier_selector.h"
#include "entropy_explorer/core/exploration/goal_selector.h"

namespace entropy_explorer::exploration {

enum class GoalSelectorType { kEntropy, kFrontier, kEntropyGain };

/// "entropy", "frontier", "entropy_gain" (the launch argument `goal_selector`).
const char* ToString(GoalSelectorType type);
/// The type named by `name` ("entropy", "frontier" or "entropy_gain"); nullopt for anything
/// else.
std::optional<GoalSelectorType> ParseGoalSelectorType(const std::string& name);

/// A new selector of `type` with its config (the other configs are ignored). Throws
/// std::invalid_argument when that config is invalid.
std::unique_ptr<GoalSelector> MakeGoalSelector(
    GoalSelectorType type, const EntropyGoalSelectorConfig& entropy = EntropyGoalSelectorConfig(),
    const FrontierSelectorConfig& frontier = FrontierSelectorConfig(),
    const EntropyGainSelectorConfig& entropy_gain = EntropyGainSelectorConfig());

}  // namespace entropy_explorer::exploration
