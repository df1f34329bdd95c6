#include "io/json.hpp"

namespace exoleg::io {

nlohmann::json stats_json(const IntegratorStats& s) {
  return {{"method", s.method},
          {"steps", s.steps},
          {"rhs_evals", s.rhs_evals},
          {"jacobian_evals", s.jacobian_evals},
          {"fd_jacobian_rhs_evals", s.fd_jacobian_rhs_evals},
          {"linear_setups", s.linear_setups},
          {"error_test_failures", s.error_test_failures},
          {"nonlinear_iterations", s.nonlinear_iterations},
          {"nonlinear_failures", s.nonlinear_failures},
          {"last_step", s.last_step},
          {"t_reached", s.t_reached}};
}

}  // namespace exoleg::io
