// exoleg CLI: what every subcommand shares — strict parsing of numbers and vectors, the model
// options (subject and overrides), and the error types that main() turns into exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "exoleg/exoleg.hpp"

namespace exoleg::cli {

/// Bad input from the user: exit status 2, one line on stderr, nothing on stdout.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A computation that failed at run time (e.g. the integrator gave up): exit status 3.
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a subcommand does once its options are parsed: it writes its whole output to `out`
/// (main prints it only if the action succeeded, so a failure leaves stdout empty).
using Action = std::function<void(std::ostream& out)>;

/// One finite number; `option` names the option in the error message.
double parse_number(const std::string& text, const std::string& option);

/// A comma-separated list of exactly `count` finite numbers ("-1.5708,0,0,0").
std::vector<double> parse_vector(const std::string& text, std::size_t count,
                                 const std::string& option, const std::string& meaning);

Eigen::Vector2d parse_vector2(const std::string& text, const std::string& option,
                              const std::string& meaning);
Eigen::Vector4d parse_vector4(const std::string& text, const std::string& option,
                              const std::string& meaning);

/// The subject and model overrides shared by every subcommand that builds a model.
struct ModelArgs {
  std::string height;
  std::string mass;
  std::string exo_mass_shank;
  std::string exo_mass_foot;
  std::string friction;
  std::string gravity;
  std::string torque_limit;

  /// Adds --height, --mass (required) and the overrides to a subcommand.
  void add_to(CLI::App& sub);
  /// The validated subject; throws UsageError naming the option and allowed range.
  [[nodiscard]] Subject<double> subject() const;
  /// The validated options; throws UsageError.
  [[nodiscard]] ModelOptions<double> options() const;
  /// Anthropometry of the subject with the options' hardware.
  [[nodiscard]] Anthropometry<double> anthropometry() const;
  /// The model; throws UsageError.
  [[nodiscard]] LegModeld model() const;
};

/// An exoleg::Error as a one-line message that names the CLI option (e.g. "--height").
std::string describe(const Error& e);

/// JSON helpers: Eigen vectors as arrays, matrices as nested arrays (rows first).
nlohmann::json to_json(const Eigen::Vector2d& v);
nlohmann::json to_json(const Eigen::Vector4d& v);
nlohmann::json to_json(const Eigen::Matrix2d& m);

/// Registration functions, one per subcommand (cmd_<name>.cpp).
void add_params_command(CLI::App& app, Action& action);
void add_eval_command(CLI::App& app, Action& action);
void add_simulate_command(CLI::App& app, Action& action);
void add_reproduce_command(CLI::App& app, Action& action);
void add_control_command(CLI::App& app, Action& action);
void add_linearize_command(CLI::App& app, Action& action);
void add_equilibria_command(CLI::App& app, Action& action);

}  // namespace exoleg::cli
