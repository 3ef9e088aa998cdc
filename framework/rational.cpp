#include "framework/rational.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace piezosim {

std::int64_t gcd64(std::int64_t a, std::int64_t b) {
  a = a < 0 ? -a : a;
  b = b < 0 ? -b : b;
  while (b != 0) {
    const std::int64_t r = a % b;
    a = b;
    b = r;
  }
  return a;
}

std::optional<std::int64_t> lcm64(std::int64_t a, std::int64_t b) {
  if (a == 0 || b == 0) return std::int64_t{0};
  const std::int64_t g = gcd64(a, b);
  std::int64_t result = 0;
  if (__builtin_mul_overflow(a / g, b, &result)) return std::nullopt;
  return result;
}

std::string Rational::str() const {
  if (den == 1) return std::to_string(num);
  return std::to_string(num) + "/" + std::to_string(den);
}

std::optional<Rational> Rational::from_double(double x) {
  if (!std::isfinite(x) || x < 0.0) return std::nullopt;
  if (x == 0.0) return Rational{0, 1};
  // Continued-fraction convergents h/k of x; the first whose quotient rounds to x exactly is the
  // fraction with the smallest denominator that does (a convergent is a best approximation).
  constexpr double kMaxDen = 1e15;
  long double h_prev = 1, h = std::floor(static_cast<long double>(x));
  long double k_prev = 0, k = 1;
  long double rest = static_cast<long double>(x) - h;
  for (int iter = 0; iter < 64; ++iter) {
    if (h > 9.0e18L || k > kMaxDen) return std::nullopt;
    const auto num = static_cast<std::int64_t>(h);
    const auto den = static_cast<std::int64_t>(k);
    if (static_cast<double>(num) / static_cast<double>(den) == x) {
      const std::int64_t g = gcd64(num, den);
      return Rational{num / g, den / g};
    }
    if (rest == 0.0L) break;
    const long double inv = 1.0L / rest;
    const long double a = std::floor(inv);
    rest = inv - a;
    const long double h_next = a * h + h_prev;
    const long double k_next = a * k + k_prev;
    h_prev = h;
    h = h_next;
    k_prev = k;
    k = k_next;
  }
  return std::nullopt;
}

std::optional<Rational> Rational::parse(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0') return std::nullopt;
    return from_double(v);
  }
  const std::string a = text.substr(0, slash);
  const std::string b = text.substr(slash + 1);
  char* end_a = nullptr;
  char* end_b = nullptr;
  errno = 0;
  const long long p = std::strtoll(a.c_str(), &end_a, 10);
  const long long q = std::strtoll(b.c_str(), &end_b, 10);
  if (a.empty() || b.empty() || *end_a != '\0' || *end_b != '\0' || errno != 0 || p < 0 || q <= 0) {
    return std::nullopt;
  }
  const std::int64_t g = gcd64(p, q);
  return Rational{p / (g == 0 ? 1 : g), q / (g == 0 ? 1 : g)};
}

}  // namespace piezosim
