// exoleg firmware: a fixed-buffer text line with integer and fixed-point output, so the SIL
// images print without printf (newlib's printf can pull in malloc).
#pragma once

#include <cstdint>

namespace exoleg::fw {

class Line {
 public:
  Line& text(const char* s) noexcept {
    while (*s != '\0') put(*s++);
    return *this;
  }
  Line& integer(std::int64_t v) noexcept {
    if (v < 0) {
      put('-');
      return unsigned_integer(static_cast<std::uint64_t>(-(v + 1)) + 1u);
    }
    return unsigned_integer(static_cast<std::uint64_t>(v));
  }
  Line& unsigned_integer(std::uint64_t v) noexcept {
    char digits[21];
    int n = 0;
    do {
      digits[n++] = static_cast<char>('0' + static_cast<int>(v % 10u));
      v /= 10u;
    } while (v != 0u);
    while (n > 0) put(digits[--n]);
    return *this;
  }
  /// v with `decimals` digits after the point (at most 9), in float arithmetic only.
  Line& fixed(float v, int decimals) noexcept {
    if (v != v) return text("nan");
    if (v < 0.0f) {
      put('-');
      v = -v;
    }
    if (v > 1.0e9f) return text("inf");
    std::uint32_t scale = 1u;
    for (int i = 0; i < decimals; ++i) scale *= 10u;
    std::uint32_t ip = static_cast<std::uint32_t>(v);
    std::uint32_t frac =
        static_cast<std::uint32_t>((v - static_cast<float>(ip)) * static_cast<float>(scale) + 0.5f);
    if (frac >= scale) {
      frac -= scale;
      ++ip;
    }
    unsigned_integer(ip);
    if (decimals > 0) {
      put('.');
      for (std::uint32_t s = scale / 10u; s > 0u; s /= 10u)
        put(static_cast<char>('0' + (frac / s) % 10u));
    }
    return *this;
  }
  Line& space() noexcept {
    put(' ');
    return *this;
  }
  /// The line with its newline, NUL-terminated; the buffer restarts empty.
  const char* finish() noexcept {
    buffer_[n_] = '\n';  // put() keeps n_ <= kSize - 2: room for the newline and the NUL
    buffer_[n_ + 1] = '\0';
    n_ = 0;
    return buffer_;
  }

 private:
  static constexpr int kSize = 192;
  void put(char c) noexcept {
    if (n_ < kSize - 2) buffer_[n_++] = c;
  }
  char buffer_[kSize] = {};
  int n_ = 0;
};

}  // namespace exoleg::fw
