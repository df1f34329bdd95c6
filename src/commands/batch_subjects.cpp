// exoleg batch: the subjects CSV of --subjects from its text (commands/batch_subjects.hpp).
#include "commands/batch_subjects.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "io/csv_reader.hpp"

namespace exoleg::cli {
namespace {

/// The columns a subjects file of a leg of N joints may have: height and mass are required,
/// the others (theta1, omega1, ..., thetaN, omegaN, tau1 ... tauN) default to --state and
/// --torque.
std::vector<std::string> columns_of(int n) {
  std::vector<std::string> c = {"height", "mass"};
  for (int i = 1; i <= n; ++i) {
    c.push_back("theta" + std::to_string(i));
    c.push_back("omega" + std::to_string(i));
  }
  for (int i = 1; i <= n; ++i) c.push_back("tau" + std::to_string(i));
  return c;
}

/// The names of columns [first, last) joined by commas.
std::string joined(const std::vector<std::string>& c, int first, int last) {
  std::string s;
  for (int k = first; k < last; ++k) s += (k > first ? "," : "") + c[static_cast<std::size_t>(k)];
  return s;
}

/// "height,mass (required), theta1,...,omegaN [rad, rad/s], tau1,...,tauN [N m]": the allowed
/// columns, for the message of an unknown one.
std::string allowed_columns(const std::vector<std::string>& c, int n) {
  return "height,mass (required), " + joined(c, 2, 2 + 2 * n) + " [rad, rad/s], " +
         joined(c, 2 + 2 * n, 2 + 3 * n) + " [N m]" +
         (n == 2 ? " (theta3,omega3,tau3 with --links 3)" : "");
}

}  // namespace

template <int N>
std::vector<BatchCase<double, N>> parse_subjects(
    const std::string& text, const std::string& path, const SimulationProblem<double, N>& base,
    const typename BatchLeg<double, N>::Options& model_options) {
  const std::vector<std::string> names = columns_of(N);
  CsvReader csv(text, path, "--subjects", /*comments=*/true);
  std::vector<int> column;  // index into names of each file column
  std::vector<BatchCase<double, N>> cases;
  if (csv.read_header()) {
    std::vector<bool> has(names.size(), false);
    for (const std::string& f : csv.header()) {
      const auto it = std::find(names.begin(), names.end(), f);
      if (it == names.end()) {
        csv.fail("unknown column '" + f + "'; allowed: " + allowed_columns(names, N));
      }
      const int k = static_cast<int>(it - names.begin());
      if (has[static_cast<std::size_t>(k)]) csv.fail("column '" + f + "' appears twice");
      has[static_cast<std::size_t>(k)] = true;
      column.push_back(k);
    }
    if (!has[0] || !has[1]) csv.fail("the header must name the columns height and mass");
  }
  while (csv.next_row()) {
    csv.require_header_width();
    if (cases.size() >= kMaxSubjects) {
      csv.fail("more than " + std::to_string(kMaxSubjects) + " subjects");
    }
    BatchCase<double, N> c;
    c.model_options = model_options;
    c.problem = base;
    for (std::size_t i = 0; i < column.size(); ++i) {
      const int k = column[i];
      const double v = parse_number(csv.fields()[i],
                                    csv.where() + "column " + names[static_cast<std::size_t>(k)]);
      if (k == 0) c.subject.height = v;
      if (k == 1) c.subject.mass = v;
      if (k >= 2 && k < 2 + 2 * N) c.problem.initial_state(k - 2) = v;
      if (k >= 2 + 2 * N) c.problem.torque.constant(k - 2 - 2 * N) = v;
    }
    if (const Error e = validate(c.subject)) csv.fail(to_string(e));
    if (const Error e = validate(c.problem)) csv.fail(to_string(e));
    cases.push_back(c);
  }
  if (column.empty() || cases.empty()) {
    throw UsageError("--subjects: '" + path + "' has no header line or no subject rows");
  }
  return cases;
}

template std::vector<BatchCase<double, 2>> parse_subjects<2>(
    const std::string&, const std::string&, const SimulationProblem<double, 2>&,
    const BatchLeg<double, 2>::Options&);
template std::vector<BatchCase<double, 3>> parse_subjects<3>(
    const std::string&, const std::string&, const SimulationProblem<double, 3>&,
    const BatchLeg<double, 3>::Options&);

}  // namespace exoleg::cli
