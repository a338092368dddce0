#include "wmr/model/torch.hpp"

#include <algorithm>
#include <stdexcept>

#include "wmr/model/validate.hpp"

namespace wmr::model {

void Validate(const TorchParams& p) {
  RequireNonNegative("torch.l_min_m", p.l_min_m);
  RequirePositive("torch.l_max_m", p.l_max_m);
  RequirePositive("torch.max_rate_m_s", p.max_rate_m_s);
  if (!(p.l_min_m < p.l_max_m)) {
    throw std::invalid_argument("torch.l_min_m must be < torch.l_max_m");
  }
}

}  // namespace wmr::model
