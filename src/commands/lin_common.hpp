// exoleg CLI: helpers shared by `exoleg linearize` and `exoleg equilibria`.
#pragma once

#include <complex>
#include <string>

#include "common/cli.hpp"

namespace exoleg::cli::lin {

/// "a + b i" with 6 significant digits.
std::string complex_text(const std::complex<double>& z);

/// The error of an equilibrium request beyond the limit torques, naming the option.
[[noreturn]] void throw_no_equilibrium(const Error& e, const std::string& option);

}  // namespace exoleg::cli::lin
