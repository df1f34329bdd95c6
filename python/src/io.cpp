// exoleg._core: the io target's readers and writers (io/), so that the package writes and
// reads files by the CLI's rules (docs/inputs.md): atomic writes, devices and FIFOs written
// through, bounded reads, the one log reader.
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include <algorithm>
#include <string>
#include <tuple>

#include "binding.hpp"
#include <nanobind/stl/function.h>
#include <nanobind/stl/vector.h>

#include "io/animation_run.hpp"
#include "io/atomic_file.hpp"
#include "io/bounded_read.hpp"
#include "io/csv.hpp"
#include "io/error.hpp"
#include "io/session_log.hpp"

namespace exoleg::python {

namespace {

/// Runs an io call: a rejected path or file (io::InputError) -> ValueError, a failure of the
/// system (io::Failure) -> RuntimeError; the message names `argument` as io wrote it.
template <class F>
auto io_call(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const io::InputError& e) {
    throw nb::value_error(e.what());
  }
}

void write_file(const std::string& path, const nb::bytes& data, const std::string& argument) {
  const std::string content(data.c_str(), data.size());
  io_call([&] {
    nb::gil_scoped_release release;
    io::write_file_atomically(path, content, argument);
    return 0;
  });
}

void write_text(const std::string& path, const std::string& text, const std::string& argument) {
  io_call([&] {
    nb::gil_scoped_release release;
    io::write_file_atomically(path, text, argument);
    return 0;
  });
}

/// A session log of N joints read by the io target's log reader: t (n,), q (n, N), tau (n, N),
/// qd (n, N) or (0, N).
template <int N>
std::tuple<Array, Array, Array, Array> read_session_log(const std::string& path,
                                                        const std::string& argument) {
  const io::JointLogFile<N> file = io_call([&] {
    const std::string text = io::read_text_file(path, argument);
    if constexpr (N == 2) {
      return io::parse_log(text, path, argument);
    } else {
      return io::parse_log3(text, path, argument);
    }
  });
  const ident::JointLog<N>& log = file.log;
  const std::size_t n = log.t.size();
  const auto joints = static_cast<std::size_t>(N);
  double* t = nullptr;
  double* q = nullptr;
  double* tau = nullptr;
  double* qd = nullptr;
  const std::size_t m = log.qd.size();
  std::tuple<Array, Array, Array, Array> out{new_array({n}, t), new_array({n, joints}, q),
                                             new_array({n, joints}, tau),
                                             new_array({m, joints}, qd)};
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = log.t[i];
    for (std::size_t j = 0; j < joints; ++j) {
      q[joints * i + j] = log.q[i](static_cast<Eigen::Index>(j));
      tau[joints * i + j] = log.tau[i](static_cast<Eigen::Index>(j));
    }
  }
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < joints; ++j) {
      qd[joints * i + j] = log.qd[i](static_cast<Eigen::Index>(j));
    }
  }
  return out;
}

/// A run to animate, read and checked by io's reader (as `exoleg animate --input`): its
/// column names and a (rows, columns) array.
std::tuple<std::vector<std::string>, Array> read_animation_run(const std::string& path,
                                                               const std::string& argument,
                                                               int joints) {
  const io::AnimationRun run =
      io_call([&] { return io::read_animation_run(path, argument, joints); });
  double* out = nullptr;
  Array a = new_array({run.rows(), run.columns.size()}, out);
  std::copy(run.values.begin(), run.values.end(), out);
  return {run.columns, a};
}

/// A file another program writes (the animation: matplotlib): produce(tmp) writes a new
/// temporary path next to `path` ending in `suffix`, renamed to `path` after it returns (io's
/// produce_file_atomically: nothing is left behind when it raises).
void produce_file(const std::string& path, const std::string& suffix,
                  const std::function<void(const std::string&)>& produce,
                  const std::string& argument) {
  io_call([&] {
    io::produce_file_atomically(path, suffix, produce, argument);
    return 0;
  });
}

}  // namespace

void bind_io(nb::module_& mod) {
  mod.def("write_file", &write_file, nb::arg("path"), nb::arg("data"), nb::arg("argument"),
          "Writes bytes at path by the CLI's rules (io/atomic_file.hpp); ValueError for a path "
          "that may not be written (naming `argument`), RuntimeError when the system fails");
  mod.def("write_file", &write_text, nb::arg("path"), nb::arg("text"), nb::arg("argument"));
  mod.def("read_session_log", &read_session_log<2>, nb::arg("path"), nb::arg("argument"),
          "The log CSV at path (io's log reader): t [s], q [rad], tau [N m], qd [rad/s] or "
          "an empty (0, 2) array; ValueError naming `argument`, the line and the column");
  mod.def("read_session_log3", &read_session_log<3>, nb::arg("path"), nb::arg("argument"),
          "read_session_log of a 3-link log (theta1..3, tau1..3; omega1..3 optional): arrays "
          "(n, 3)");
  mod.def("read_animation_run", &read_animation_run, nb::arg("path"), nb::arg("argument"),
          nb::arg("joints") = 2,
          "The run's CSV at path as `exoleg animate` reads it, for a leg of `joints` joints (2 "
          "or 3): (columns, values (rows, columns))");
  mod.def("produce_file", &produce_file, nb::arg("path"), nb::arg("suffix"), nb::arg("produce"),
          nb::arg("argument"),
          "produce(tmp) writes a temporary file, then renamed to path (io's "
          "produce_file_atomically)");
}

}  // namespace exoleg::python
