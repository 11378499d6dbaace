#include "entropy_explorer/core/planning/query_sampler.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "entropy_explorer/core/common/random.h"
#include "entropy_explorer/core/common/validation.h"

namespace entropy_explorer::planning {

ValidationErrors QuerySamplerConfig::Validate() const {
  ValidationErrors e;
  if (count <= 0) e.push_back("count must be > 0, got " + std::to_string(count));
  if (!(min_distance_m >= 0.0) || !std::isfinite(min_distance_m)) {
    e.push_back("min_distance_m must be a finite number >= 0, got " +
                std::to_string(min_distance_m));
  }
  if (max_attempts <= 0)
    e.push_back("max_attempts must be > 0, got " + std::to_string(max_attempts));
  return e;
}

std::vector<PlanningQuery> SampleReachableQueries(const PlanningGrid& grid,
                                                  const std::vector<std::uint8_t>& candidates,
                                                  const QuerySamplerConfig& config,
                                                  std::uint64_t seed) {
  ValidationErrors errors = config.Validate();
  for (const std::string& e : grid.Validate()) errors.push_back("grid: " + e);
  if (candidates.size() != static_cast<size_t>(grid.info.NumCells())) {
    errors.push_back("candidates has " + std::to_string(candidates.size()) + " entries, the grid " +
                     std::to_string(grid.info.NumCells()) + " cells");
  }
  ThrowIfErrors(errors, "invalid SampleReachableQueries input:");
  const std::vector<int> label = LabelFreeComponents(grid);
  std::vector<int> pool;
  for (int i = 0; i < grid.info.NumCells(); ++i) {
    if (candidates[i] != 0 && label[i] >= 0) pool.push_back(i);
  }
  std::vector<PlanningQuery> queries;
  if (pool.empty()) return queries;
  std::mt19937_64 rng(DeriveSeed(seed, "planning_queries"));
  const auto draw = [&]() {
    const auto k =
        static_cast<size_t>(NormalSampler::Uniform(rng) * static_cast<double>(pool.size()));
    return pool[k < pool.size() ? k : pool.size() - 1];
  };
  const double min_sq = config.min_distance_m * config.min_distance_m;
  for (long attempt = 0;
       attempt < config.max_attempts && static_cast<int>(queries.size()) < config.count;
       ++attempt) {
    const int s = draw();
    const int g = draw();
    if (label[s] != label[g]) continue;
    const Cell start = grid.info.CellOfIndex(s);
    const Cell goal = grid.info.CellOfIndex(g);
    if ((grid.info.CellCenter(start) - grid.info.CellCenter(goal)).squaredNorm() < min_sq) continue;
    queries.push_back({start, goal});
  }
  return queries;
}

}  // namespace entropy_explorer::planning
