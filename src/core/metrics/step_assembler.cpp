#include "entropy_explorer/core/metrics/step_assembler.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace entropy_explorer::metrics {

StepAssembler::StepAssembler(double dt_s) {
  if (!std::isfinite(dt_s) || !(std::llround(dt_s * 1e9) > 0) || dt_s > 1e6) {
    throw std::invalid_argument("StepAssembler: dt_s must be finite and > 0, got " +
                                std::to_string(dt_s));
  }
  dt_ns_ = std::llround(dt_s * 1e9);
}

std::optional<StepRecord> StepAssembler::Open(std::int64_t step, const StepRecord& part) {
  std::optional<StepRecord> done = std::move(open_);
  open_ = StepRecord();
  open_->step = step;
  open_->time_s = static_cast<double>(step * dt_ns_) / 1e9;
  if (pending_state_) {
    open_->MergeFrom(*pending_state_);
    pending_state_.reset();
  }
  open_->MergeFrom(part);
  return done;
}

std::optional<StepRecord> StepAssembler::AddMeasurement(std::int64_t step,
                                                        const StepRecord& part) {
  if (step < 0 || (open_ && step < open_->step)) {
    ++dropped_;
    return std::nullopt;
  }
  if (open_ && step == open_->step) {
    open_->MergeFrom(part);
    return std::nullopt;
  }
  return Open(step, part);
}

std::optional<StepRecord> StepAssembler::AddState(std::int64_t step, const StepRecord& part) {
  if (open_ && step <= open_->step) {
    open_->MergeFrom(part);
    return std::nullopt;
  }
  if (step < 0) {
    if (!pending_state_) pending_state_ = StepRecord();
    pending_state_->MergeFrom(part);
    return std::nullopt;
  }
  return Open(step, part);
}

std::optional<StepRecord> StepAssembler::Flush() {
  std::optional<StepRecord> done = std::move(open_);
  open_.reset();
  return done;
}

}  // namespace entropy_explorer::metrics
