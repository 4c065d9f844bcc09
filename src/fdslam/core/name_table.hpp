#pragma once
// An enum's names, written once: the table gives each value its name, name_of() reads it one way and
// value_of() the other, with one error message for a name that is none of them.
//
//   inline constexpr NameTable<Layout, 2> kLayoutNames{{{Layout::Tum, "tum"}, {Layout::IclNuim, "icl"}}};
//   std::string to_string(Layout l) { return name_of(kLayoutNames, l); }
//   Layout parse_layout(const std::string& s) { return value_of(kLayoutNames, s, "data-set layout"); }
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "fdslam/core/error.hpp"

namespace fdslam {

template <class Enum, std::size_t N>
using NameTable = std::array<std::pair<Enum, std::string_view>, N>;

/// The value's name; "unknown" for a value the table lacks (a programmer error that must not crash a
/// report).
template <class Enum, std::size_t N>
std::string name_of(const NameTable<Enum, N>& names, Enum value) {
  for (const auto& [v, name] : names)
    if (v == value) return std::string(name);
  return "unknown";
}

/// The names in table order, ", "-separated (for messages and --help).
template <class Enum, std::size_t N>
std::string names_in(const NameTable<Enum, N>& names) {
  std::string out;
  for (const auto& [v, name] : names) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

/// The value named `name`. Throws InputError "<what> '<name>' is none of <names>" otherwise.
template <class Enum, std::size_t N>
Enum value_of(const NameTable<Enum, N>& names, std::string_view name, std::string_view what) {
  for (const auto& [v, n] : names)
    if (n == name) return v;
  throw InputError(std::string(what) + " '" + std::string(name) + "' is none of " + names_in(names));
}

}  // namespace fdslam
