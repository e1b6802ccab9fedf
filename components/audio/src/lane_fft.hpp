#pragma once
// Real FFTs of several signals at once, one signal in each SIMD lane: every
// butterfly does the same arithmetic in every lane, so there is no shuffle
// anywhere, and how many lanes a vector holds (8 with AVX-512, 4 with AVX2,
// 2 with SSE2 or NEON) changes the speed, never a lane's bits. GCC's vector
// extensions lower the same source to each; the file that includes this
// must not contract a * b + c into an FMA (-ffp-contract=off), which one
// target has and another not.
//
// The algorithm (Oppenheim & Schafer, Discrete-Time Signal Processing, 3rd
// ed., 9.3 and problem 9.52 / Press et al., Numerical Recipes, 12.3): the n
// real samples packed as n/2 complex ones z[k] = x[2k] + i x[2k+1], an
// in-place decimation-in-time transform of z read in bit-reversed order
// (radix 4, and one radix-2 stage when log2(n/2) is odd), then the split
// X[k] = E[k] + exp(-2 pi i k / n) O[k] with E = (Z[k] + conj Z[m-k]) / 2
// and O = (Z[k] - conj Z[m-k]) / 2i.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace daf::audio::lanes {

// W doubles, and W floats, as one vector each; aligned to their size
// explicitly (GCC gives a vector wider than the target's registers 16-byte
// alignment, on which a wider target's aligned loads fault). Each width
// should be used only where the CPU has registers that wide: GCC lowers a
// wider one piece by piece through the stack, ten times slower.
template <std::size_t W>
struct Lanes;
template <>
struct Lanes<8> {
  typedef double Vec __attribute__((vector_size(64), aligned(64)));
  typedef float VecF __attribute__((vector_size(32), aligned(32)));
};
template <>
struct Lanes<4> {
  typedef double Vec __attribute__((vector_size(32), aligned(32)));
  typedef float VecF __attribute__((vector_size(16), aligned(16)));
};
template <>
struct Lanes<2> {
  typedef double Vec __attribute__((vector_size(16), aligned(16)));
  typedef float VecF __attribute__((vector_size(8), aligned(8)));
};
// Vectors of W lanes on 64-byte alignment (std::vector, or any template
// given the vector type, drops the type's alignment with its attribute, and
// an aligned load of unaligned memory faults).
template <std::size_t W>
class VecArray {
 public:
  using Vec = typename Lanes<W>::Vec;
  explicit VecArray(std::size_t count = 0) { resize(count); }
  ~VecArray() { std::free(data_); }
  VecArray(const VecArray&) = delete;
  VecArray& operator=(const VecArray&) = delete;
  void resize(std::size_t count) {
    if (count <= size_) return;
    std::free(data_);
    const std::size_t bytes = (count * sizeof(Vec) + 63) / 64 * 64;
    data_ = static_cast<Vec*>(std::aligned_alloc(64, bytes));
    if (!data_) throw std::bad_alloc();
    size_ = count;
  }
  Vec* data() { return data_; }
  Vec& operator[](std::size_t i) { return data_[i]; }

 private:
  Vec* data_ = nullptr;
  std::size_t size_ = 0;
};

// The constants of a real transform of n = 2m points (n a power of two, at
// least 8), made once per size.
struct RealFftPlan {
  std::size_t n, m;
  std::vector<std::uint32_t> bit_reversed;     // m entries
  std::vector<double> twiddle_re, twiddle_im;  // exp(-2 pi i k / m), k < m
  std::vector<double> split_re, split_im;      // exp(-2 pi i k / n), k <= m

  explicit RealFftPlan(std::size_t size) : n(size), m(size / 2) {
    if (n < 8 || (n & (n - 1)) != 0) throw std::invalid_argument("lane FFT: size " + std::to_string(n) + " is not a power of two >= 8");
    unsigned bits = 0;
    while ((std::size_t{1} << bits) < m) ++bits;
    bit_reversed.resize(m);
    for (std::size_t k = 0; k < m; ++k) {
      std::uint32_t r = 0;
      for (unsigned b = 0; b < bits; ++b) r |= static_cast<std::uint32_t>((k >> b) & 1) << (bits - 1 - b);
      bit_reversed[k] = r;
    }
    unit_circle(m, m, twiddle_re, twiddle_im);
    unit_circle(n, m + 1, split_re, split_im);
  }

 private:
  // exp(-2 pi i k / period) for k < count, exact at the quarter turns
  // (cos(pi / 2) in double is 6e-17, not 0).
  static void unit_circle(std::size_t period, std::size_t count, std::vector<double>& re, std::vector<double>& im) {
    re.resize(count);
    im.resize(count);
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t quarter = period / 4;
      if (k % quarter == 0) {
        static constexpr double kCos[4] = {1, 0, -1, 0}, kSin[4] = {0, 1, 0, -1};
        re[k] = kCos[k / quarter % 4];
        im[k] = -kSin[k / quarter % 4];
        continue;
      }
      const double angle = 2 * M_PI * static_cast<double>(k) / static_cast<double>(period);
      re[k] = std::cos(angle);
      im[k] = -std::sin(angle);
    }
  }
};

// u, b <- u + w b, u - w b: one radix-2 butterfly.
template <class Vec>
[[gnu::always_inline]] inline void butterfly(Vec& ur, Vec& ui, Vec& br, Vec& bi, double wr, double wi) {
  const Vec tr = br * wr - bi * wi, ti = br * wi + bi * wr;
  br = ur - tr, bi = ui - ti;
  ur = ur + tr, ui = ui + ti;
}

// Transforms the signals whose sample s is sample(s) (a Vec, one signal a
// lane) and hands each bin k = 0 .. n/2 to emit(k, re, im), in order. re
// and im are scratch of plan.m Vecs each.
template <class Vec, class Sample, class Emit>
[[gnu::always_inline]] inline void real_fft(const RealFftPlan& plan, Vec* re, Vec* im, Sample&& sample, Emit&& emit) {
  const std::size_t m = plan.m;
  // Bit-reversed load with the first two stages (twiddles 1 and -i) fused.
  for (std::size_t k = 0; k < m; k += 4) {
    Vec ar[4], ai[4];
    for (std::size_t j = 0; j < 4; ++j) {
      const std::size_t at = 2 * std::size_t{plan.bit_reversed[k + j]};
      ar[j] = sample(at);
      ai[j] = sample(at + 1);
    }
    const Vec r0 = ar[0] + ar[1], i0 = ai[0] + ai[1], r1 = ar[0] - ar[1], i1 = ai[0] - ai[1];
    const Vec r2 = ar[2] + ar[3], i2 = ai[2] + ai[3], r3 = ar[2] - ar[3], i3 = ai[2] - ai[3];
    re[k] = r0 + r2, im[k] = i0 + i2;
    re[k + 2] = r0 - r2, im[k + 2] = i0 - i2;
    re[k + 1] = r1 + i3, im[k + 1] = i1 - r3;  // (r3 + i i3) times -i is i3 - i r3
    re[k + 3] = r1 - i3, im[k + 3] = i1 + r3;
  }
  // The remaining stages two at a time where they pair up, as one radix-4
  // stage (Oppenheim & Schafer 9.5): with w = exp(-2 pi i j / 2len) the
  // pair's four outputs take three products, w^2 a1, w a2 and w^3 a3, where
  // two radix-2 stages take four; the last stage alone when their number is
  // odd.
  std::size_t len = 8;
  for (; 2 * len <= m; len *= 4) {
    const std::size_t h = len / 2, step = m / (2 * len);
    for (std::size_t j = 0; j < h; ++j) {
      const double w1r = plan.twiddle_re[j * step], w1i = plan.twiddle_im[j * step];
      const double w2r = plan.twiddle_re[2 * j * step], w2i = plan.twiddle_im[2 * j * step];
      const double w3r = plan.twiddle_re[3 * j * step], w3i = plan.twiddle_im[3 * j * step];
      for (std::size_t s = j; s < m; s += 2 * len) {
        const Vec a0r = re[s], a0i = im[s], a1r = re[s + h], a1i = im[s + h];
        const Vec a2r = re[s + 2 * h], a2i = im[s + 2 * h], a3r = re[s + 3 * h], a3i = im[s + 3 * h];
        const Vec tr = a1r * w2r - a1i * w2i, ti = a1r * w2i + a1i * w2r;
        const Vec pr = a2r * w1r - a2i * w1i, pi = a2r * w1i + a2i * w1r;
        const Vec qr = a3r * w3r - a3i * w3i, qi = a3r * w3i + a3i * w3r;
        const Vec t0r = a0r + tr, t0i = a0i + ti, t1r = a0r - tr, t1i = a0i - ti;
        const Vec u0r = pr + qr, u0i = pi + qi, u1r = pr - qr, u1i = pi - qi;
        re[s] = t0r + u0r, im[s] = t0i + u0i;
        re[s + 2 * h] = t0r - u0r, im[s + 2 * h] = t0i - u0i;
        re[s + h] = t1r + u1i, im[s + h] = t1i - u1r;  // t1 - i u1
        re[s + 3 * h] = t1r - u1i, im[s + 3 * h] = t1i + u1r;  // t1 + i u1
      }
    }
  }
  if (len <= m) {
    const std::size_t half = len / 2, step = m / len;
    for (std::size_t j = 0; j < half; ++j) {
      const double wr = plan.twiddle_re[j * step], wi = plan.twiddle_im[j * step];
      for (std::size_t s = j; s < m; s += len) butterfly(re[s], im[s], re[s + half], im[s + half], wr, wi);
    }
  }
  for (std::size_t k = 0; k <= m; ++k) {
    const std::size_t a = k == m ? 0 : k, b = k == 0 ? 0 : m - k;
    const Vec zr = re[a], zi = im[a], cr = re[b], ci = im[b];
    const Vec er = (zr + cr) * 0.5, ei = (zi - ci) * 0.5;
    const Vec odd_r = (zi + ci) * 0.5, odd_i = (cr - zr) * 0.5;
    const double wr = plan.split_re[k], wi = plan.split_im[k];
    emit(k, er + (odd_r * wr - odd_i * wi), ei + (odd_r * wi + odd_i * wr));
  }
}

}  // namespace daf::audio::lanes
