#include "wmr/model/command.hpp"

#include <cmath>

namespace wmr::model {

bool IsFinite(const Command& c) {
  const bool wheels =
      c.mode == CommandMode::kTorque ? c.tau_nm.allFinite() : c.wheel_speed_sp_rad_s.allFinite();
  return wheels && std::isfinite(c.torch_rate_m_s);
}

}  // namespace wmr::model
