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

// The integers of `values` for (decimals, scale), if every sample decodes back to itself.
// Branch-free blocks (no early exit, no floating-point min/max), so that the compiler
// vectorises the check; most wrong candidates still fail in the first block.
__attribute__((noinline, optimize("O3"))) bool TryIntegers(const std::vector<double>& values, int decimals,
                                                          double scale, std::vector<std::int32_t>& out,
                                                          std::int32_t& lo, std::int32_t& hi) {
  const std::size_t n = values.size();
  out.resize(n);
  const double* v = values.data();
  std::int32_t* o = out.data();
  const double limit = static_cast<double>(std::numeric_limits<std::int32_t>::max());
  const double p10 = kPow10[decimals];
  const double to_integer = p10 / scale;  // an estimate: the check below is exact
  constexpr std::size_t kBlock = 2048;
  for (std::size_t b = 0; b < n; b += kBlock) {
    const std::size_t e = std::min(n, b + kBlock);
    int exact = 1;
    for (std::size_t i = b; i < e; ++i) {
      const double x = v[i];
      const double q = std::nearbyint(x * to_integer);
      const int masked = x != x;                   // NaN
      const int in_range = std::abs(q) < limit;    // false for NaN
      const int decodes = (q / p10) * scale == x;  // Decode(q) == x; false for NaN
      exact &= (decodes & in_range) | masked;
      const double safe = (in_range & !masked) ? q : 0.0;
      o[i] = masked ? kMaskedI32 : static_cast<std::int32_t>(safe);
    }
    if (!exact) return false;
  }
  std::int32_t l = std::numeric_limits<std::int32_t>::max(), h = std::numeric_limits<std::int32_t>::min() + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const bool masked = o[i] == kMaskedI32;
    l = std::min(l, masked ? l : o[i]);
    h = std::max(h, masked ? h : o[i]);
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
  std::vector<std::int32_t> n;
  for (double scale : kScales) {
    for (int d = 0; d <= kMaxDecimals; ++d) {
      std::int32_t lo, hi;
      if (!TryIntegers(values, d, scale, n, lo, hi)) continue;  // most fail at the first samples
      e.decimals = d;
      e.scale = scale;
      if (lo > kMaskedI16 && hi <= std::numeric_limits<std::int16_t>::max()) {
        e.encoding = SampleEncoding::kI16;
        e.i16.assign(n.begin(), n.end());  // in range, and kMaskedI32 narrows to kMaskedI16 below
        for (std::size_t i = 0; i < n.size(); ++i)
          if (n[i] == kMaskedI32) e.i16[i] = kMaskedI16;
      } else {
        e.encoding = SampleEncoding::kI32;
        e.i32 = std::move(n);
      }
      return e;
    }
  }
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
