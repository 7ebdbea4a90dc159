// SPDX-License-Identifier: GPL-3.0-or-later
// Writes the bundled sample data (sample_data/README.md says what is in it and what the main
// job must find). Deterministic: the same seed gives the same files byte for byte.
//
//   build/tools/make_sample_data sample_data
//   build/tools/make_sample_data --plain FILE LENGTH_M   (a fault-free record, for benchmarks)
#include <fmt/format.h>
#include <iconv.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "trackwave/core/numbers.hpp"
#include "trackwave/core/units.hpp"
#include "trackwave/dsp/generator.hpp"
#include "trackwave/dsp/spectra.hpp"

namespace {

using trackwave::units::kPi;

// A file opened for writing, or a message naming it and why it cannot be written.
std::ofstream Create(const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
  f.exceptions(std::ios::badbit | std::ios::failbit);  // a full disk ends the run with a message too
  return f;
}
using trackwave::units::MToMm;

constexpr std::uint64_t kSeed = 20261213;
constexpr double kSpacing = 0.25;       // m
constexpr double kStart = 100000.0;     // m (km 100)
constexpr double kLength = 12000.0;     // m
// Injected faults (chainage in m).
constexpr double kLongWaveStart = 104020.0, kLongWaveLength = 110.0, kLongWaveAmplitude = 6.5e-3;
constexpr int kLongWaveWaves = 3;
constexpr double kDip = 107300.0, kDipLength = 8.0, kDipDepth = 12e-3;
constexpr double kGapFrom = 108800.0, kGapTo = 108900.0;
constexpr double kBadFrom = 109500.0, kBadTo = 109520.0;
// The Chinese-layout run: the same track, against the kilometre direction.
constexpr double kCnFrom = 103000.0, kCnTo = 108000.0;
// Line HSR-B's viaduct: 32 m spans leave a periodic pattern in the level of both rails.
constexpr double kViaductStart = 202000.0, kViaductEnd = 204000.0, kSpanM = 32.0, kSpanAmplitude = 0.5e-3;

std::vector<double> Draw(const char* model, std::size_t n, std::uint64_t seed) {
  const auto& m = trackwave::dsp::FindSpectrumModel(model);
  return trackwave::dsp::GenerateIrregularity([&](double f) { return m.Density(f); }, n, kSpacing,
                                              1.0 / m.max_wavelength_m, 1.0 / m.min_wavelength_m, seed);
}

// Left and right rails share 80 % of their variance: each stays on the model spectrum.
void Pair(const char* model, std::size_t n, std::uint64_t seed, std::vector<double>& left, std::vector<double>& right) {
  auto common = Draw(model, n, seed), a = Draw(model, n, seed + 1), b = Draw(model, n, seed + 2);
  left.resize(n);
  right.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    left[i] = std::sqrt(0.8) * common[i] + std::sqrt(0.2) * a[i];
    right[i] = std::sqrt(0.8) * common[i] + std::sqrt(0.2) * b[i];
  }
}

std::string Utf8ToGbk(const std::string& s) {
  iconv_t cd = iconv_open("GBK", "UTF-8");
  std::string out(s.size() * 2 + 16, '\0');
  char* in = const_cast<char*>(s.data());
  std::size_t in_left = s.size(), out_left = out.size();
  char* o = out.data();
  if (iconv(cd, &in, &in_left, &o, &out_left) == static_cast<std::size_t>(-1)) {
    std::perror("iconv");
    std::exit(1);
  }
  iconv_close(cd);
  out.resize(out.size() - out_left);
  return out;
}

// A British recording-car ASCII export (uk-recording-car-ascii): line ECM1, track 2100, 31 Aug
// 2026, mile 100 0 yd onwards every 0.21 yd for 2 km, tab separated, CRLF, a units line, WGS 84
// coordinates along a straight line heading 20 degrees east of north, and 40 empty TopLS fields.
void WriteBritish(const std::string& path) {
  constexpr double kYard = 0.9144, kStep = 0.21 * kYard, kMetres = 2000.0;
  const auto n = static_cast<std::size_t>(kMetres / kStep) + 1;
  const auto& level = trackwave::dsp::FindSpectrumModel("cn-ballastless-level");
  auto draw = [&](std::uint64_t seed) {
    return trackwave::dsp::GenerateIrregularity([&](double f) { return level.Density(f); }, n, kStep,
                                                1.0 / level.max_wavelength_m, 1.0 / level.min_wavelength_m, seed);
  };
  const auto left = draw(kSeed + 200), right = draw(kSeed + 201);
  std::ofstream f = Create(path);
  f << "ELR: ECM1\tTrack Id: 2100\tStart Eighth: 100/0\tEnd Eighth: 101/2\tDate(DD/MM/YYYY): 31/08/2026\r\n\r\n"
       "Locn\tLocn\tLocn\tTwist1\tTwist2\tAligMS\tAligML\tTopML\tCrosslevel\tGauge\tTopRS\tTopLS\tVelocity\t"
       "Gradient\tCant Def\tCurvature\tLatitude\tLongitude\r\n"
       "mile\tyards\tchs\tmm\tmm\tmm\tmm\tmm\tmm\tmm\tmm\tmm\tkm/h\t%\tmm\t1/km\tdeg\tdeg\r\n";
  constexpr double kLat0 = 52.9, kLon0 = -0.65, kBearing = 20.0 * kPi / 180, kMetresPerDegree = 111320.0;
  const auto lag = static_cast<std::size_t>(3.0 / kStep);  // twist over 3 m
  for (std::size_t i = 0; i < n; ++i) {
    const double yards = 0.21 * static_cast<double>(i), d = yards * kYard;
    const int mile = 100 + static_cast<int>(yards / 1760.0);
    const double in_mile = yards - 1760.0 * (mile - 100);
    const double cross = left[i] - right[i], cross_lag = i >= lag ? left[i - lag] - right[i - lag] : cross;
    const double lat = kLat0 + d * std::cos(kBearing) / kMetresPerDegree;
    const double lon = kLon0 + d * std::sin(kBearing) / (kMetresPerDegree * std::cos(kLat0 * kPi / 180));
    const bool gap = i >= 5000 && i < 5040;
    f << fmt::format("{}\t{:.2f}\t{:.2f}\t{:.2f}\t\t{:.2f}\t{:.2f}\t{:.2f}\t{:.2f}\t{:.2f}\t{:.2f}\t{}\t{:.1f}\t0.10\t\t0.00\t"
                     "{:.7f}\t{:.7f}\r\n",
                     mile, in_mile, in_mile / 22.0, MToMm(cross - cross_lag), 0.0, 0.0, MToMm(0.5 * (left[i] + right[i])),
                     MToMm(cross), 0.3 * std::sin(d / 40.0), MToMm(right[i]),
                     gap ? std::string() : fmt::format("{:.2f}", MToMm(left[i])), 200.0 + 0.8 * std::sin(d / 500.0),
                     lat, lon);
  }
}

// Little-endian fields of a CIT file (docs/formats.md, "CIT binary"): written here without the
// reader's code.
template <typename T>
void Put(std::string& b, T v) {
  b.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void PutString(std::string& b, const std::string& s, std::size_t capacity) {
  b += static_cast<char>(s.size());
  b += s;
  b.append(capacity - s.size(), '\0');
}

// A CIT binary run (cn-cit-binary), version 3.x (rows XOR 0x80): the track of line_a_up.csv
// from 110 000 to 111 000 m, 4 samples a metre, against the kilometre direction, in the car's
// frame (its left rail is the track's right, lateral signs reversed).
void WriteCit(const std::string& path, const std::vector<double>& chainage, const std::vector<double>& ll_l,
              const std::vector<double>& ll_r, const std::vector<double>& al_l, const std::vector<double>& al_r) {
  const std::vector<std::pair<std::string, std::string>> channels{
      {"Km", "km"},          {"Meter", "m"},       {"L_Prof_SC", "mm"},  {"R_Prof_SC", "mm"}, {"L_Align_SC", "mm"},
      {"R_Align_SC", "mm"},  {"Gage", "mm"},       {"Crosslevel", "mm"}, {"Speed", "km/h"}};
  std::string b;
  Put<std::int32_t>(b, 1);
  PutString(b, "3.1.0", 20);
  PutString(b, "HSRA", 4);
  PutString(b, Utf8ToGbk("示例高速"), 20);
  Put<std::int32_t>(b, 1);
  PutString(b, "CIT-380", 20);
  PutString(b, "2026-11-23", 10);
  PutString(b, "14:05:00", 8);
  for (std::int32_t v : {0, 1}) Put(b, v);
  for (float v : {111.0f, 110.0f}) Put(b, v);
  for (std::int32_t v : {4, static_cast<std::int32_t>(channels.size())}) Put(b, v);
  for (std::size_t k = 0; k < channels.size(); ++k) {
    Put(b, static_cast<std::int32_t>(k + 1));
    PutString(b, channels[k].first, 20);
    PutString(b, "", 20);
    for (float v : {k < 2 ? 1.0f : channels[k].second == "mm" ? 100.0f : 10.0f, 0.0f}) Put(b, v);
    PutString(b, channels[k].second, 10);
  }
  Put<std::int32_t>(b, 0);  // no extra block
  for (std::size_t i = chainage.size(); i-- > 0;) {
    const double c = chainage[i];
    if (c < 110000.0 || c > 111000.0) continue;
    const double km = std::floor(c / 1000.0);
    const double v[] = {km, (c - 1000.0 * km) * 4, MToMm(ll_r[i]) * 100, MToMm(ll_l[i]) * 100, -MToMm(al_r[i]) * 100,
                        -MToMm(al_l[i]) * 100, MToMm(al_l[i] - al_r[i]) * 100, -MToMm(ll_l[i] - ll_r[i]) * 100, 3000.0};
    for (double x : v) {
      const auto raw = static_cast<std::int16_t>(std::lround(x));
      for (int k = 0; k < 2; ++k) b += static_cast<char>(((raw >> (8 * k)) & 0xFF) ^ 0x80);
    }
  }
  Create(path) << b;
}

}  // namespace

// Line HSR-B, 6 km of slab track from km 200 with a viaduct of 32 m spans over 202 000-204 000 m:
// a sinusoid of 0.5 mm and the span's period added to both rails' level over the viaduct.
void WriteViaduct(const std::string& path) {
  constexpr double start = 200000.0, length = 6000.0;
  const auto n = static_cast<std::size_t>(length / kSpacing) + 1;
  std::vector<double> ll_l, ll_r, al_l, al_r;
  Pair("cn-ballastless-level", n, kSeed + 20, ll_l, ll_r);
  Pair("cn-ballastless-alignment", n, kSeed + 30, al_l, al_r);
  std::ofstream f = Create(path);
  f << "# line: HSR-B\n# track: up\n# direction: increasing\n# date: 2026-11-22\n"
       "# vehicle: synthetic inspection car\n# measurement_system: inertial (synthetic, trackwave make_sample_data)\n"
       "# wavelength_min_m: 1.5\n# wavelength_max_m: 200\n"
    << fmt::format("# generator: TB/T 3352-2014 level and alignment spectra, seed {}; viaduct of {:g} m spans, "
                   "{:g} mm, {:.0f}-{:.0f} m\n", kSeed + 20, kSpanM, MToMm(kSpanAmplitude), kViaductStart, kViaductEnd)
    << "chainage_m,ll_left_mm,ll_right_mm,al_left_mm,al_right_mm,speed_kmh\n";
  for (std::size_t i = 0; i < n; ++i) {
    const double c = start + kSpacing * static_cast<double>(i);
    const double span = c >= kViaductStart && c < kViaductEnd ? kSpanAmplitude * std::sin(2 * kPi * (c - kViaductStart) / kSpanM) : 0.0;
    f << fmt::format("{:.2f},{:.3f},{:.3f},{:.3f},{:.3f},{:.1f}\n", c, MToMm(ll_l[i] + span), MToMm(ll_r[i] + span),
                     MToMm(al_l[i]), MToMm(al_r[i]), 350.0);
  }
}

constexpr const char* kUsage =
    "usage: make_sample_data OUTPUT_DIR                 the sample data, into an existing folder\n"
    "       make_sample_data --plain FILE LENGTH_M      one fault-free record of LENGTH_M metres\n";

// The record length of `--plain` [m], or a message naming the value and what was expected.
double ParseLength(const std::string& text) {
  const auto length = trackwave::ParseReal(text);
  if (!length || !(*length >= 1 && *length <= 1e7))
    throw std::invalid_argument(fmt::format("LENGTH_M = \"{}\": expected a length in metres from 1 to 1e7", text));
  return *length;
}

int Run(int argc, char** argv) {
  const std::string first = argc > 1 ? argv[1] : "";
  if (argc == 2 && (first == "--help" || first == "-h")) {
    std::cout << kUsage;
    return 0;
  }
  const bool plain = argc == 4 && first == "--plain";
  if ((argc != 2 && !plain) || (!plain && first.rfind('-', 0) == 0)) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string dir = plain ? "" : first;
  if (!plain && !std::filesystem::is_directory(dir))
    throw std::invalid_argument(fmt::format("OUTPUT_DIR = \"{}\": expected an existing folder", dir));
  const double length = plain ? ParseLength(argv[3]) : kLength;
  const auto n = static_cast<std::size_t>(length / kSpacing) + 1;
  std::vector<double> ll_l, ll_r, al_l, al_r;
  Pair("cn-ballastless-level", n, kSeed, ll_l, ll_r);
  Pair("cn-ballastless-alignment", n, kSeed + 10, al_l, al_r);
  std::vector<double> chainage(n), speed(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double c = kStart + kSpacing * static_cast<double>(i);
    chainage[i] = c;
    speed[i] = 350.0 + 1.5 * std::sin(2 * kPi * (c - kStart) / 3700.0);  // km/h, cruise control ripple
    if (plain) continue;
    if (c >= kLongWaveStart && c < kLongWaveStart + kLongWaveWaves * kLongWaveLength) {
      const double w = kLongWaveAmplitude * std::sin(2 * kPi * (c - kLongWaveStart) / kLongWaveLength);
      ll_l[i] += w;
      ll_r[i] += w;
    }
    if (c >= kDip && c < kDip + kDipLength) ll_l[i] -= kDipDepth * 0.5 * (1 - std::cos(2 * kPi * (c - kDip) / kDipLength));
  }

  // 1. Canonical trackwave-csv, running with the kilometres.
  {
    std::ofstream f = Create(plain ? std::string(argv[2]) : dir + "/line_a_up.csv");
    f << "# line: HSR-A\n# track: up\n# direction: increasing\n# date: 2026-11-20\n"
         "# vehicle: synthetic inspection car\n# measurement_system: inertial (synthetic, trackwave make_sample_data)\n"
         "# wavelength_min_m: 1.5\n# wavelength_max_m: 200\n"
      << fmt::format("# generator: TB/T 3352-2014 level and alignment spectra, seed {}\n", kSeed)
      << "chainage_m,ll_left_mm,ll_right_mm,al_left_mm,al_right_mm,gauge_mm,cross_level_mm,speed_kmh\n";
    for (std::size_t i = 0; i < n; ++i) {
      const double c = chainage[i];
      if (!plain && c > kGapFrom && c < kGapTo) continue;
      const bool bad = !plain && c >= kBadFrom && c < kBadTo;
      f << fmt::format("{:.2f},{:.3f},{:.3f},{:.3f},{},{:.3f},{:.3f},{:.1f}\n", c, MToMm(ll_l[i]), MToMm(ll_r[i]),
                       MToMm(al_l[i]), bad ? std::string("ERR") : fmt::format("{:.3f}", MToMm(al_r[i])),
                       MToMm(al_l[i] - al_r[i]), MToMm(ll_l[i] - ll_r[i]), speed[i]);
    }
  }
  if (plain) {
    std::cout << "wrote " << n << " rows to " << argv[2] << "\n";
    return 0;
  }
  // 2. Chinese inspection-train layout, GBK, against the kilometres, in the train's frame:
  //    its left rail is the track's right rail and lateral values change sign.
  {
    std::string text = "# line: HSR-A\n# track: up\n# 线路名称: 示例高速铁路\n# 检测车: 综合检测列车 (synthetic)\n# date: 2026-11-21\n"
                       "公里,米,左高低,右高低,左轨向,右轨向,轨距,水平,三角坑,速度,标志,事件\n";
    const double base = 2.5;  // twist base [m]
    const auto twist_lag = static_cast<std::size_t>(base / kSpacing);
    for (std::size_t i = n; i-- > 0;) {
      const double c = chainage[i];
      if (c < kCnFrom || c > kCnTo) continue;
      const double km = std::floor(c / 1000.0);
      const double cross_vehicle = -(ll_l[i] - ll_r[i]);
      const double cross_prev = i + twist_lag < n ? -(ll_l[i + twist_lag] - ll_r[i + twist_lag]) : cross_vehicle;
      const char* event = (c >= 105000 && c < 105032) ? "桥" : "";
      text += fmt::format("{:.0f},{:.2f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.1f},{},{}\n", km, c - km * 1000.0,
                          MToMm(ll_r[i]), MToMm(ll_l[i]), MToMm(-al_r[i]), MToMm(-al_l[i]), MToMm(al_l[i] - al_r[i]),
                          MToMm(cross_vehicle), MToMm(cross_vehicle - cross_prev), 300.0, event[0] ? 1 : 0, event);
    }
    std::ofstream f = Create(dir + "/line_a_down_cn_gbk.csv");
    f << Utf8ToGbk(text);
  }
  // 3. A month later, the same car on the same track: its odometer 13 m ahead and reading 0.05 %
  //    long, fresh measurement noise, the long wave grown to 7.2 mm and the dip to 13 mm. No
  //    date inside: it is in the file name, as inspection exports often have it.
  {
    constexpr double kAhead = 13.0, kStretch = 1.0005, kGrowLong = 7.2e-3 / kLongWaveAmplitude, kGrowDip = 13.0 / 12.0;
    std::vector<double> l = ll_l, r = ll_r;
    for (std::size_t i = 0; i < n; ++i) {
      const double c = chainage[i];
      if (c >= kLongWaveStart && c < kLongWaveStart + kLongWaveWaves * kLongWaveLength) {
        const double w = kLongWaveAmplitude * std::sin(2 * kPi * (c - kLongWaveStart) / kLongWaveLength);
        l[i] += (kGrowLong - 1) * w;
        r[i] += (kGrowLong - 1) * w;
      }
      if (c >= kDip && c < kDip + kDipLength)
        l[i] -= (kGrowDip - 1) * kDipDepth * 0.5 * (1 - std::cos(2 * kPi * (c - kDip) / kDipLength));
    }
    auto at = [&](const std::vector<double>& v, double x) {
      const double t = std::clamp((x - kStart) / kSpacing, 0.0, static_cast<double>(n - 2));
      const auto i = static_cast<std::size_t>(t);
      return v[i] + (t - static_cast<double>(i)) * (v[i + 1] - v[i]);
    };
    trackwave::dsp::GaussianSource noise(kSeed + 99);
    std::ofstream f = Create(dir + "/line_a_up_20261218.csv");
    f << "# line: HSR-A\n# track: up\n# direction: increasing\n"
         "# vehicle: synthetic inspection car\n# measurement_system: inertial (synthetic, trackwave make_sample_data)\n"
         "# wavelength_min_m: 1.5\n# wavelength_max_m: 200\n"
      << fmt::format("# generator: the track of line_a_up.csv a month later, seed {}\n", kSeed)
      << "chainage_m,ll_left_mm,ll_right_mm,al_left_mm,al_right_mm,gauge_mm,cross_level_mm,speed_kmh\n";
    // Recorded chainage xr of true chainage x: xr = x + 13 + 0.0005 (x - start).
    for (double xr = kStart + kAhead; xr <= kStart + kAhead + kLength * kStretch - 20.0; xr += kSpacing) {
      const double x = kStart + (xr - kStart - kAhead) / kStretch;
      auto m = [&](double v) { return MToMm(v + 0.1e-3 * noise.Next()); };
      const double a = at(l, x), b = at(r, x), al = at(al_l, x), ar = at(al_r, x);
      // The noise drawn in a fixed order (right rail's alignment first, as the bundled files
      // have it): the order in which a call's arguments are evaluated differs between compilers.
      const double noisy_ar = m(ar), noisy_al = m(al), noisy_b = m(b), noisy_a = m(a);
      f << fmt::format("{:.2f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.1f}\n", xr, noisy_a, noisy_b, noisy_al,
                       noisy_ar, MToMm(al - ar), MToMm(a - b), at(speed, x));
    }
  }
  // 4. Line A's chainage -> coordinates file (a generated alignment, not a real line): from
  // 30.6 N 114.3 E heading 30 degrees east of north, straight for 4 km, a right-hand curve of
  // 8000 m radius over 20 degrees, then straight; a point every 100 m.
  {
    std::ofstream f = Create(dir + "/line_a_coordinates.csv");
    f << "# line: HSR-A (a generated alignment for the sample data, not a real line)\n"
         "chainage_m,latitude,longitude\n";
    constexpr double kEarthRadius = 6371008.8, kLat0 = 30.6, kLon0 = 114.3, kRadius = 8000, kCurveStart = 104000;
    const double curve_end = kCurveStart + kRadius * 20 * kPi / 180;
    double east = 0, north = 0, previous = kStart - 200;
    for (double c = kStart - 200; c <= kStart + kLength + 200; c += 100) {
      // The heading at the middle of the step [rad from north]: 30 degrees, turning 20 more.
      const double mid = 0.5 * (c + previous);
      const double turned = std::clamp((mid - kCurveStart) / kRadius, 0.0, (curve_end - kCurveStart) / kRadius);
      const double heading = 30 * kPi / 180 + turned;
      east += (c - previous) * std::sin(heading);
      north += (c - previous) * std::cos(heading);
      previous = c;
      f << fmt::format("{:.0f},{:.7f},{:.7f}\n", c, kLat0 + north / kEarthRadius * 180 / kPi,
                       kLon0 + east / (kEarthRadius * std::cos(kLat0 * kPi / 180)) * 180 / kPi);
    }
  }
  WriteBritish(dir + "/ecm1_2100_uk_ascii.txt");
  WriteCit(dir + "/line_a_down_cit_v3.cit", chainage, ll_l, ll_r, al_l, al_r);
  WriteViaduct(dir + "/line_b_viaduct.csv");
  std::cout << "wrote " << dir << "/line_a_up.csv, " << dir << "/line_a_down_cn_gbk.csv, " << dir
            << "/line_a_up_20261218.csv, " << dir << "/line_a_coordinates.csv, " << dir << "/ecm1_2100_uk_ascii.txt, "
            << dir << "/line_a_down_cit_v3.cit and " << dir << "/line_b_viaduct.csv\n";
  return 0;
}

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::cerr << "make_sample_data: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "make_sample_data: " << e.what() << "\n";
    return 1;
  }
}
