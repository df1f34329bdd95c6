// exoleg benchmarks: registration of the control-tick benchmarks (bench_control.cpp).
#pragma once

namespace exoleg::bench {
void register_control_benchmarks();
}  // namespace exoleg::bench
