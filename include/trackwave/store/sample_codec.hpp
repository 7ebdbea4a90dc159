// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The lossless encodings of a sample blob (docs/schema.md,
// segment_samples). Recording-car exports write decimals with a few digits in mm, km/h or m/s^2,
// and the reader turns each into (digits / 10^decimals) * unit factor. Such a channel is stored
// as those integers (2 or 4 bytes a sample instead of 8) with the decimals and the factor, and
// decodes to exactly the doubles read. Anything else (resampled, scaled by a profile) stays
// float64. Encode checks every sample, so an encoding is chosen only if it gives back each one.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "trackwave/core/record.hpp"

namespace trackwave::store {

enum class SampleEncoding { kF64, kI16, kI32 };

const char* ToString(SampleEncoding e);
/// Throws std::invalid_argument for a name that is none of f64, i16, i32.
SampleEncoding ParseSampleEncoding(const std::string& name);
std::size_t BytesPerSample(SampleEncoding e);

/// How the integers of an i16 or i32 blob lie in it. kPlain: one fixed-width integer a sample.
/// kDelta8: each sample as its change from the previous sample kept (an int8 in -127..127), or,
/// where the change is larger or the sample masked, the byte 0x80 and the sample itself as a
/// little-endian int32 (masked: the int32 minimum; a masked sample changes no later delta).
/// Track geometry changes by hundredths of a millimetre from one sample to the next, so a
/// recording car's channel takes about a byte a sample instead of two.
enum class SamplePacking { kPlain, kDelta8 };

const char* ToString(SamplePacking p);
/// Throws std::invalid_argument for a name that is not delta8.
SamplePacking ParseSamplePacking(const std::string& name);

struct EncodedSamples {
  SampleEncoding encoding = SampleEncoding::kF64;
  SamplePacking packing = SamplePacking::kPlain;  ///< i16/i32 only
  int decimals = 0;     ///< i16/i32: value = (n / 10^decimals) * scale
  double scale = 1.0;   ///< i16/i32: the unit factor to SI (1e-3 for mm, 1/3.6 for km/h, ...)
  std::vector<std::int16_t> i16;
  std::vector<std::int32_t> i32;
  std::vector<std::uint8_t> packed;  ///< kDelta8
  std::size_t packed_count = 0;      ///< kDelta8: samples in `packed`
  /// The blob's bytes (the caller's doubles for f64: no copy).
  const void* data(const std::vector<double>& values) const;
  std::size_t size_bytes(const std::vector<double>& values) const;
  /// Samples in the blob.
  std::size_t count(const std::vector<double>& values) const;
};

/// The smallest lossless encoding of `values` (NaN = masked: the type's minimum integer).
/// Decoding it gives values equal (==) to the originals; the sign of a zero is not kept.
EncodedSamples EncodeSamples(const std::vector<double>& values);

/// The blobs of every channel of every segment of a record (EncodeSamples of each): a batch
/// encodes on its workers and hands this to Database::InsertRun with the same record.
using EncodedRecord = std::vector<std::map<Channel, EncodedSamples>>;
EncodedRecord EncodeRecord(const TrackRecord& record);

/// Decodes `count` samples of `blob` into `out`. A kPlain blob's size must be
/// count * BytesPerSample(encoding) (the caller checks it); a kDelta8 blob of `bytes` bytes
/// must hold exactly `count` samples, else std::invalid_argument says where it does not.
void DecodeSamples(SampleEncoding encoding, int decimals, double scale, const void* blob, std::size_t count,
                   double* out, SamplePacking packing = SamplePacking::kPlain, std::size_t bytes = 0);

}  // namespace trackwave::store
