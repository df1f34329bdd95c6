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

LogFile parse_log(const std::string& content, const std::string& path,
                  const std::string& option) {
  CsvReader csv(content, path, option);
  if (!csv.read_header()) throw InputError(option + ": '" + path + "' is empty");
  const std::vector<std::string>& header = csv.header();
  const char* required[] = {"t", "theta1", "theta2", "tau1", "tau2"};
  long c[5];
  for (int i = 0; i < 5; ++i) {
    c[i] = csv.column(required[i]);
    if (c[i] < 0) {
      throw InputError(option + ": '" + path + "' has no column '" + required[i] +
                       "' (the header must name t, theta1, theta2, tau1, tau2; omega1, omega2 "
                       "optional)");
    }
  }
  const long w1 = csv.column("omega1"), w2 = csv.column("omega2");
  const bool has_qd = w1 >= 0 && w2 >= 0;
  long need = *std::max_element(c, c + 5);
  if (has_qd) need = std::max(need, std::max(w1, w2));
  LogFile file;
  ident::SessionLog& log = file.log;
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
    log.q.emplace_back(num(c[1]), num(c[2]));
    log.tau.emplace_back(num(c[3]), num(c[4]));
    if (has_qd) log.qd.emplace_back(num(w1), num(w2));
    file.line.push_back(csv.line());
  }
  return file;
}

LogFile read_session_log(const std::string& path, const std::string& option) {
  return parse_log(read_text_file(path, option), path, option);
}

}  // namespace exoleg::io
