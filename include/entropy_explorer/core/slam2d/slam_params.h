#pragma once

#include <map>
#include <string>

#include "entropy_explorer/core/common/types.h"
#include "entropy_explorer/core/slam2d/slam_2d.h"

namespace entropy_explorer::slam2d {

/// Overrides fields of `config` from a YAML file (`config/slam_from_bag.yaml` lists every key
/// with its unit and default): a map under the top-level key `slam2d`, whose keys are the field
/// names of Slam2dConfig (nested maps for `field`, `grid`, `local_window`, `refine` and
/// `loop_window`). Keys left out keep their value. Returns every problem, each naming its key:
/// the file unreadable or not YAML, no `slam2d` map, an unknown key, a value of the wrong type
/// (numbers, integers, true/false), and then config->Validate()'s own complaints.
ValidationErrors LoadSlam2dParams(const std::string& path, Slam2dConfig* config);

/// Every key LoadSlam2dParams accepts ("slam2d.field.sigma_hit_m", ...) with `config`'s value
/// as YAML writes it.
std::map<std::string, std::string> Slam2dParamValues(const Slam2dConfig& config);

}  // namespace entropy_explorer::slam2d
