// exoleg batch: the subjects CSV of --subjects from its text (commands/batch_subjects.hpp).
#include "commands/batch_subjects.hpp"

#include <algorithm>
#include <iterator>
#include <string>
#include <vector>

#include "io/csv_reader.hpp"

namespace exoleg::cli {
namespace {

/// The columns a subjects file may have: height and mass are required, the others default
/// to --state and --torque.
const char* const kColumns[] = {"height", "mass",   "theta1", "omega1",
                                "theta2", "omega2", "tau1",   "tau2"};

}  // namespace

std::vector<BatchCase<double>> parse_subjects(const std::string& text, const std::string& path,
                                              const SimulationProblem<double>& base,
                                              const ModelOptions<double>& model_options) {
  CsvReader csv(text, path, "--subjects", /*comments=*/true);
  std::vector<int> column;  // index into kColumns of each file column
  std::vector<BatchCase<double>> cases;
  if (csv.read_header()) {
    bool has[8] = {};
    for (const std::string& f : csv.header()) {
      const auto it = std::find_if(std::begin(kColumns), std::end(kColumns),
                                   [&f](const char* c) { return f == c; });
      if (it == std::end(kColumns)) {
        csv.fail("unknown column '" + f +
                 "'; allowed: height,mass (required), theta1,omega1,theta2,omega2 [rad, rad/s], "
                 "tau1,tau2 [N m]");
      }
      const int k = static_cast<int>(it - std::begin(kColumns));
      if (has[k]) csv.fail("column '" + f + "' appears twice");
      has[k] = true;
      column.push_back(k);
    }
    if (!has[0] || !has[1]) csv.fail("the header must name the columns height and mass");
  }
  while (csv.next_row()) {
    csv.require_header_width();
    if (cases.size() >= kMaxSubjects) {
      csv.fail("more than " + std::to_string(kMaxSubjects) + " subjects");
    }
    BatchCase<double> c;
    c.model_options = model_options;
    c.problem = base;
    for (std::size_t i = 0; i < column.size(); ++i) {
      const int k = column[i];
      const double v = parse_number(csv.fields()[i], csv.where() + "column " + kColumns[k]);
      if (k == 0) c.subject.height = v;
      if (k == 1) c.subject.mass = v;
      if (k >= 2 && k <= 5) c.problem.initial_state(k - 2) = v;
      if (k >= 6) c.problem.torque.constant(k - 6) = v;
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

}  // namespace exoleg::cli
