// A downstream program: uses exoleg as an installed package and checks one number of the
// paper (the G(1,1) coefficient after eq. 25, 19.0664 N m for 1.90 m / 90 kg).
#include <cmath>
#include <cstdio>
#include <exoleg/exoleg.hpp>

int main() {
  const auto model = exoleg::try_make_leg_model(exoleg::Subject<double>{1.90, 90.0});
  if (!model.ok()) return 1;
  const double g1 = exoleg::coefficients(model.value()).g1;
  const Eigen::Vector2d qdd = exoleg::forward_dynamics(
      model.value(), Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0));
  std::printf("g1 = %.4f N m, released from the horizontal: qdd = [%.3f, %.3f] rad/s^2\n", g1,
              qdd(0), qdd(1));
  return (std::abs(g1 - 19.0664) < 5e-5 && qdd(0) < 0) ? 0 : 1;
}
