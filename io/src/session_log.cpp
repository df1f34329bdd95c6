// exoleg io: a session's log CSV (io/session_log.hpp), read by the one CSV reader.
#include "io/session_log.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "io/bounded_read.hpp"
#include "io/csv_reader.hpp"
#include "io/error.hpp"
#include "io/number.hpp"

namespace exoleg::io {

namespace {

/// The columns t, theta1..thetaN, tau1..tauN, omega1..omegaN of a log of N joints.
template <int N>
JointLogFile<N> parse_joint_log(const std::string& content, const std::string& path,
                                const std::string& option) {
  CsvReader csv(content, path, option);
  if (!csv.read_header()) throw InputError(option + ": '" + path + "' is empty");
  const std::vector<std::string>& header = csv.header();
  std::vector<std::string> required{"t"};
  std::string listing = "t";
  std::string optional;
  for (const char* name : {"theta", "tau"}) {
    for (int j = 1; j <= N; ++j) {
      required.push_back(name + std::to_string(j));
      listing += ", " + required.back();
    }
  }
  for (int j = 1; j <= N; ++j) optional += (j > 1 ? ", omega" : "omega") + std::to_string(j);
  constexpr std::size_t kColumns = static_cast<std::size_t>(1 + 2 * N);
  long c[kColumns];
  for (std::size_t i = 0; i < required.size(); ++i) {
    c[i] = csv.column(required[i]);
    if (c[i] < 0) {
      throw InputError(option + ": '" + path + "' has no column '" + required[i] +
                       "' (the header must name " + listing + "; " + optional + " optional)");
    }
  }
  long w[static_cast<std::size_t>(N)];
  bool has_qd = true;
  for (int j = 0; j < N; ++j) {
    w[j] = csv.column("omega" + std::to_string(j + 1));
    has_qd = has_qd && w[j] >= 0;
  }
  long need = *std::max_element(c, c + kColumns);
  if (has_qd) need = std::max(need, *std::max_element(w, w + N));
  JointLogFile<N> file;
  ident::JointLog<N>& log = file.log;
  while (csv.next_row()) {
    if (log.t.size() >= kMaxLogRows) {
      throw InputError(option + ": '" + path + "' has more than " + std::to_string(kMaxLogRows) +
                       " rows");
    }
    const std::vector<std::string>& f = csv.fields();
    if (static_cast<long>(f.size()) <= need) csv.fail("too few columns");
    const std::string where = csv.where() + "column ";
    auto num = [&](long col) {
      const auto i = static_cast<std::size_t>(col);
      return parse_number(f[i], where + header[i]);
    };
    log.t.push_back(num(c[0]));
    JointVector<double, N> q, tau, qd;
    for (int j = 0; j < N; ++j) q(j) = num(c[1 + j]);
    for (int j = 0; j < N; ++j) tau(j) = num(c[1 + N + j]);
    log.q.push_back(q);
    log.tau.push_back(tau);
    if (has_qd) {
      for (int j = 0; j < N; ++j) qd(j) = num(w[j]);
      log.qd.push_back(qd);
    }
    file.line.push_back(csv.line());
  }
  return file;
}

}  // namespace

LogFile parse_log(const std::string& content, const std::string& path,
                  const std::string& option) {
  return parse_joint_log<2>(content, path, option);
}

LogFile3 parse_log3(const std::string& content, const std::string& path,
                    const std::string& option) {
  return parse_joint_log<3>(content, path, option);
}

LogFile read_session_log(const std::string& path, const std::string& option) {
  return parse_log(read_text_file(path, option), path, option);
}

}  // namespace exoleg::io
