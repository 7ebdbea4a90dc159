// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to vtsdm: reading parameter files (vehicle, track) in TOML with errors that name the
// file, the key, the value and what was expected.
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <toml++/toml.h>

#include "trackwave/core/error.hpp"

namespace trackwave::vtsdm::detail {

inline toml::table ParseTomlFile(const std::string& text, const std::string& origin) {
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}: line {}: {}", origin, e.source().begin.line, std::string(e.description())));
  }
}

// Reads `section.key` into `out` if present (the default stays otherwise, unless required):
// numbers times `scale`, finite and >= 0; integers as they are.
class TomlReader {
 public:
  TomlReader(const toml::table& root, std::string origin) : root_(root), origin_(std::move(origin)) {}

  void Number(const char* section, const char* key, double scale, double& out, bool required = true) const {
    const toml::node* node = Find(section, key, required, "a number");
    if (!node) return;
    auto v = node->value<double>();
    if (!v) Fail(section, key, "(not a number)", "a number");
    if (!(*v >= 0) || !std::isfinite(*v)) Fail(section, key, fmt::format("{}", *v), "a finite number >= 0");
    out = *v * scale;
  }
  void Integer(const char* section, const char* key, int& out, bool required = true) const {
    const toml::node* node = Find(section, key, required, "an integer");
    if (!node) return;
    auto v = node->value<std::int64_t>();
    if (!v) Fail(section, key, "(not an integer)", "an integer");
    out = static_cast<int>(*v);
  }
  [[noreturn]] void Fail(const char* section, const char* key, const std::string& value, const char* expected) const {
    throw ConfigError(fmt::format("{}: {}.{} = {}: expected {}", origin_, section, key, value, expected));
  }

 private:
  const toml::node* Find(const char* section, const char* key, bool required, const char* expected) const {
    const auto* t = root_[section].as_table();
    const toml::node* node = t ? t->get(key) : nullptr;
    if (!node && required) Fail(section, key, "(missing)", expected);
    return node;
  }
  const toml::table& root_;
  std::string origin_;
};

}  // namespace trackwave::vtsdm::detail
