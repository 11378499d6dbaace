#include "entropy_explorer/core/exploration/goal_selector_factory.h"

namespace entropy_explorer::exploration {

const char* ToString(GoalSelectorType type) {
  switch (type) {
    case GoalSelectorType::kEntropy:
      return "entropy";
    case GoalSelectorType::kFrontier:
      return "frontier";
    case GoalSelectorType::kEntropyGain:
      return "entropy_gain";
  }
  return "";
}

std::optional<GoalSelectorType> ParseGoalSelectorType(const std::string& name) {
  if (name == "entropy") return GoalSelectorType::kEntropy;
  if (name == "frontier") return GoalSelectorType::kFrontier;
  if (name == "entropy_gain") return GoalSelectorType::kEntropyGain;
  return std::nullopt;
}

std::unique_ptr<GoalSelector> MakeGoalSelector(GoalSelectorType type,
                                               const EntropyGoalSelectorConfig& entropy,
                                               const FrontierSelectorConfig& frontier,
                                               const EntropyGainSelectorConfig& entropy_gain) {
  if (type == GoalSelectorType::kFrontier) return std::make_unique<FrontierSelector>(frontier);
  if (type == GoalSelectorType::kEntropyGain) {
    return std::make_unique<EntropyGainSelector>(entropy_gain);
  }
  return std::make_unique<EntropyGoalSelector>(entropy);
}

}  // namespace entropy_explorer::exploration
