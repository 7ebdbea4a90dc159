// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/app/psd.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "trackwave/core/error.hpp"
#include "trackwave/dsp/welch.hpp"

namespace trackwave::app {

std::string PsdSettings::Validate() const {
  if (!(segment_m > 0)) return fmt::format("window length {} m: expected > 0", segment_m);
  if (!(overlap >= 0 && overlap < 1)) return fmt::format("overlap {}: expected 0 <= overlap < 1", overlap);
  return {};
}

store::StoredPsd ComputePsd(const TrackRecord& rec, Channel ch, const PsdSettings& settings) {
  if (auto why = settings.Validate(); !why.empty()) throw ConfigError("PSD: " + why);
  if (rec.segments.empty() || !rec.Has(ch)) throw InputError(fmt::format("has no channel {}", Info(ch).name));
  const double dx = rec.segments.front().spacing_m;
  const auto n = static_cast<std::size_t>(std::llround(settings.segment_m / dx));
  dsp::WelchOptions w{n, static_cast<std::size_t>(std::floor(static_cast<double>(n) * settings.overlap))};
  if (auto why = w.Validate(); !why.empty()) throw ConfigError("PSD window/overlap: " + why);
  std::vector<dsp::SignalPiece> pieces;
  for (const auto& s : rec.segments) pieces.push_back({s.channels.at(ch).data(), s.size()});
  auto psd = dsp::WelchPsd(pieces, dx, w);
  store::StoredPsd out;
  out.channel = ch;
  out.spacing_m = dx;
  out.segment_samples = static_cast<long long>(n);
  out.overlap_samples = static_cast<long long>(w.overlap_samples);
  out.segment_m = static_cast<double>(n) * dx;
  out.overlap = settings.overlap;
  out.windows_used = static_cast<long long>(psd.windows_used);
  out.windows_skipped = static_cast<long long>(psd.windows_skipped);
  out.frequency_cpm = std::move(psd.frequency_cpm);
  out.density = std::move(psd.density);
  return out;
}

std::vector<store::StoredPsd> GeometryPsds(const TrackRecord& rec, const PsdSettings& settings,
                                           std::vector<std::string>* skipped, unsigned threads,
                                           core::LoopHelpers* helpers) {
  std::vector<Channel> channels;
  for (Channel c : {Channel::kLlLeft, Channel::kLlRight, Channel::kAlLeft, Channel::kAlRight})
    if (rec.Has(c)) channels.push_back(c);
  // Each channel's PSD or why it has none; anything else thrown stops them all.
  std::vector<std::optional<store::StoredPsd>> psds(channels.size());
  std::vector<std::string> why(channels.size());
  core::RunShared(channels.size(), threads, helpers, [&](std::size_t i) {
    try {
      psds[i] = ComputePsd(rec, channels[i], settings);
    } catch (const NumericalError& e) {
      why[i] = fmt::format("no {} PSD: {}", Info(channels[i]).name, e.what());
    }
  });
  std::vector<store::StoredPsd> out;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (psds[i]) out.push_back(std::move(*psds[i]));
    else if (skipped) skipped->push_back(why[i]);
  }
  return out;
}

void StorePsds(store::Database& db, long long run_id, const std::vector<store::StoredPsd>& psds) {
  for (const auto& p : psds) db.StorePsd(run_id, p);
}

}  // namespace trackwave::app
