// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/store/sample_codec.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "trackwave/core/units.hpp"

namespace trackwave::store {

namespace {

constexpr double kPow10[] = {1, 10, 100, 1e3, 1e4, 1e5, 1e6};
constexpr int kMaxDecimals = 6;
// The unit factors of the reader (io::UnitToSi): mm, cm, m (m/s, m/s^2), km/h, g.
constexpr double kScales[] = {units::kMetresPerMillimetre, 1.0, units::kMetresPerSecondPerKmh, 1e-2,
                                units::kMetresPerSecondSquaredPerG};
constexpr std::int32_t kMaskedI32 = std::numeric_limits<std::int32_t>::min();
constexpr std::int16_t kMaskedI16 = std::numeric_limits<std::int16_t>::min();

double Decode(std::int64_t n, int decimals, double scale) {
  return (static_cast<double>(n) / kPow10[decimals]) * scale;
}

// Whether the first samples of `values` decode from integers for (decimals, scale): most wrong
// candidates fail here, before a pass over the whole channel.
bool Probe(const std::vector<double>& values, int decimals, double scale) {
  const double limit = static_cast<double>(std::numeric_limits<std::int32_t>::max());
  const double p10 = kPow10[decimals];
  const double to_integer = p10 / scale;
  const std::size_t n = std::min<std::size_t>(values.size(), 256);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = values[i];
    if (x != x) continue;  // masked
    const double q = std::nearbyint(x * to_integer);
    if (!(std::abs(q) < limit) || (q / p10) * scale != x) return false;
  }
  return true;
}

// Writes the integers of `values` for (decimals, scale) into `out` as Int, clamped to its range,
// with their range in [lo, hi], if every sample decodes back to itself (false if one does not).
// Written as int16 straight away: only a channel whose integers leave that range takes a second
// pass, for int32. No early exit inside a block and no floating-point min/max, so that the
// compiler vectorises the loops (6 ms for a 100 km record's 7 channels, store_benchmark).
template <typename Int>
__attribute__((noinline, optimize("O3"))) bool ToIntegers(const std::vector<double>& values, int decimals, double scale,
                                                Int* out, std::int32_t& lo, std::int32_t& hi) {
  const std::size_t n = values.size();
  const double* v = values.data();
  const double limit = static_cast<double>(std::numeric_limits<std::int32_t>::max());
  const double p10 = kPow10[decimals];
  const double to_integer = p10 / scale;  // an estimate: the check below is exact
  constexpr Int kMasked = std::numeric_limits<Int>::min();
  constexpr std::int32_t kLow = std::numeric_limits<Int>::min(), kHigh = std::numeric_limits<Int>::max();
  std::int32_t l = std::numeric_limits<std::int32_t>::max(), h = std::numeric_limits<std::int32_t>::min();
  // Two simple loops per block (one loop doing both is not vectorised): the check in doubles,
  // then the integers and their range; a NaN (masked) becomes kMasked.
  constexpr std::size_t kBlock = 1024;
  double q[kBlock];
  for (std::size_t b = 0; b < n; b += kBlock) {
    const std::size_t m = std::min(n - b, kBlock);
    const double* x = v + b;
    long exact = 1;
    for (std::size_t i = 0; i < m; ++i) {
      const double r = std::nearbyint(x[i] * to_integer);
      const long masked = x[i] != x[i];
      const long decodes = ((r / p10) * scale == x[i]) & (std::abs(r) < limit);  // false for NaN
      exact &= decodes | masked;
      q[i] = decodes ? r : 0.0;
    }
    if (!exact) return false;
    Int* o = out + b;
    for (std::size_t i = 0; i < m; ++i) {
      const int masked = x[i] != x[i];
      const auto k = static_cast<std::int32_t>(q[i]);
      l = std::min(l, masked ? l : k);
      h = std::max(h, masked ? h : k);
      // Clamped to Int's range: a channel that leaves it is written again as int32.
      o[i] = masked ? kMasked : static_cast<Int>(std::min(kHigh, std::max(kLow, k)));
    }
  }
  lo = l;
  hi = h;
  return true;
}

}  // namespace

const char* ToString(SampleEncoding e) {
  switch (e) {
    case SampleEncoding::kI16: return "i16";
    case SampleEncoding::kI32: return "i32";
    case SampleEncoding::kF64: break;
  }
  return "f64";
}

SampleEncoding ParseSampleEncoding(const std::string& name) {
  if (name == "f64") return SampleEncoding::kF64;
  if (name == "i16") return SampleEncoding::kI16;
  if (name == "i32") return SampleEncoding::kI32;
  throw std::invalid_argument("sample encoding \"" + name + "\": expected f64, i16 or i32");
}

std::size_t BytesPerSample(SampleEncoding e) {
  return e == SampleEncoding::kI16 ? 2 : e == SampleEncoding::kI32 ? 4 : 8;
}

const void* EncodedSamples::data(const std::vector<double>& values) const {
  if (encoding == SampleEncoding::kI16) return i16.data();
  if (encoding == SampleEncoding::kI32) return i32.data();
  return values.data();
}

std::size_t EncodedSamples::size_bytes(const std::vector<double>& values) const {
  return values.size() * BytesPerSample(encoding);
}

EncodedSamples EncodeSamples(const std::vector<double>& values) {
  EncodedSamples e;
  for (double scale : kScales) {
    for (int d = 0; d <= kMaxDecimals; ++d) {
      if (!Probe(values, d, scale)) continue;  // most candidates fail at the first samples
      std::int32_t lo = 0, hi = 0;
      e.i16.resize(values.size());
      if (!ToIntegers(values, d, scale, e.i16.data(), lo, hi)) continue;
      e.decimals = d;
      e.scale = scale;
      // The minimum is the masked marker: an integer equal to it is stored as int32.
      if (lo > kMaskedI16 && hi <= std::numeric_limits<std::int16_t>::max()) {
        e.encoding = SampleEncoding::kI16;
      } else {
        e.i16 = {};
        e.i32.resize(values.size());
        ToIntegers(values, d, scale, e.i32.data(), lo, hi);  // exact: the pass above checked it
        e.encoding = SampleEncoding::kI32;
      }
      return e;
    }
  }
  e.i16 = {};
  return e;  // float64
}

EncodedRecord EncodeRecord(const TrackRecord& record) {
  EncodedRecord out;
  for (const auto& seg : record.segments) {
    auto& channels = out.emplace_back();
    for (const auto& [c, v] : seg.channels) channels.emplace(c, EncodeSamples(v));
  }
  return out;
}

void DecodeSamples(SampleEncoding encoding, int decimals, double scale, const void* blob, std::size_t count,
                   double* out) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (encoding == SampleEncoding::kF64) {
    std::memcpy(out, blob, count * sizeof(double));
    return;
  }
  if (decimals < 0 || decimals > kMaxDecimals) throw std::invalid_argument("sample blob: decimals out of range");
  if (encoding == SampleEncoding::kI16) {
    const auto* n = static_cast<const std::int16_t*>(blob);
    for (std::size_t i = 0; i < count; ++i) out[i] = n[i] == kMaskedI16 ? nan : Decode(n[i], decimals, scale);
  } else {
    const auto* n = static_cast<const std::int32_t*>(blob);
    for (std::size_t i = 0; i < count; ++i) out[i] = n[i] == kMaskedI32 ? nan : Decode(n[i], decimals, scale);
  }
}

}  // namespace trackwave::store
