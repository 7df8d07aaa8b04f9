// A prepared run begun, advanced and finished (scenarios.hpp): the same session
// whether it runs whole (`demcrete run`) or in parts (the Python module).
#include <stdexcept>

#include "scenario/run_session.hpp"
#include "scenario/scenarios.hpp"

namespace demcrete {

PreparedRun::PreparedRun() = default;
PreparedRun::~PreparedRun() = default;

nlohmann::json PreparedRun::run(const RunSettings& settings) {
  begin(settings);
  while (!done()) advance(session_->steps_left());
  return finish(settings_.out_dir);
}

void PreparedRun::begin(const RunSettings& settings) {
  if (session_) throw std::logic_error("the run has begun already");
  settings_ = settings;
  LoopControl control = start(settings_);
  session_ = std::make_unique<RunSession>(simulation(), std::move(control), settings_);
}

std::int64_t PreparedRun::advance(std::int64_t steps) {
  if (!session_) throw std::logic_error("the run has not begun");
  return session_->advance(steps);
}

bool PreparedRun::done() const { return session_ && session_->done(); }

std::string PreparedRun::checkpoint() {
  if (!session_) throw std::logic_error("the run has not begun");
  return session_->checkpoint_now();
}

nlohmann::json PreparedRun::finish(const std::string& out_dir) {
  if (!session_) throw std::logic_error("the run has not begun");
  simulation().gather_des();  // the end's outputs read every DE (on several ranks, on rank 0)
  return conclude(session_->result(), out_dir);
}

}  // namespace demcrete
