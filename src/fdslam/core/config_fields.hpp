#pragma once
// The one list of a configuration's fields. Beside each Config struct (the module's *_fields.hpp), a function
//
//   template <class Io>
//   void visit(Io& io, TsdfConfig& c) {
//     io.field("voxel_size", c.voxel_size, positive);
//     io.field("truncation", c.truncation, positive);
//     io.check(c.truncation >= 2.0 * c.voxel_size, "truncation", text("must be >= 2 * voxel_size", ...));
//     ...
//   }
//
// names every field by its YAML key, with the bound its value must keep, and the relations between fields.
// What walks that list (an "Io") has these members:
//
//   field(key, value[, bound])             a value (number, bool, string)
//   optional(key, std::optional[, bound])  a value or null; the bound holds when it is set
//   array(key, std::array, used[, bound])  the first `used` entries, each within the bound
//   section(key, visit)                    a nested mapping: visit(io) walks its fields
//   comment(text)                          written before the next key
//   check(ok, key, problem)                a relation between fields: unless ok, names `key` and `problem`
//
// The app reads and writes the YAML with two of them (app/config.cpp); the Validator here checks a config
// built in code against the same bounds, so that a library's constructor refuses what a config file cannot
// set. A new field is one line of its struct's visit(), with its bound.
#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "fdslam/core/error.hpp"

namespace fdslam {

/// The range a configured number must lie in; it says in words what it asks ("must be in (0, 1]"). Every
/// bound asks for a finite number: NaN and infinities are out of every bound.
class Bound {
 public:
  template <class T>
  bool admits(T value) const {
    static_assert(std::is_arithmetic_v<T>, "a bound applies to numbers");
    return admits_number(static_cast<double>(value));
  }
  /// "must be positive", "must be >= 0", "must be at least 3", "must be > 1", "must be in (0, 180]", ...
  std::string words() const;

  friend constexpr Bound at_least(double lo);
  friend constexpr Bound above(double lo);
  friend constexpr Bound at_most(double hi);
  friend constexpr Bound below(double hi);
  friend constexpr Bound in_range(Bound low, Bound high);

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr Bound(double lo, bool lo_open, double hi, bool hi_open)
      : lo_(lo), hi_(hi), lo_open_(lo_open), hi_open_(hi_open) {}
  bool admits_number(double v) const;

  double lo_, hi_;  // -inf / +inf: no end on that side
  bool lo_open_, hi_open_;
};

/// [lo, inf)
constexpr Bound at_least(double lo) {
  return Bound(lo, false, Bound::kInf, false);
}
/// (lo, inf)
constexpr Bound above(double lo) {
  return Bound(lo, true, Bound::kInf, false);
}
/// (-inf, hi]
constexpr Bound at_most(double hi) {
  return Bound(-Bound::kInf, false, hi, false);
}
/// (-inf, hi)
constexpr Bound below(double hi) {
  return Bound(-Bound::kInf, false, hi, true);
}
/// The lower end of `low` and the upper end of `high`: in_range(above(0), 1) is (0, 1].
constexpr Bound in_range(Bound low, Bound high) {
  return Bound(low.lo_, low.lo_open_, high.hi_, high.hi_open_);
}
/// [lo, hi]
constexpr Bound in_range(double lo, double hi) {
  return in_range(at_least(lo), at_most(hi));
}
/// (lo, hi] with in_range(above(lo), hi); [lo, hi) with in_range(lo, below(hi)).
constexpr Bound in_range(Bound low, double hi) {
  return in_range(low, at_most(hi));
}
constexpr Bound in_range(double lo, Bound high) {
  return in_range(at_least(lo), high);
}

inline constexpr Bound positive = above(0.0);          ///< (0, inf): "must be positive"
inline constexpr Bound non_negative = at_least(0.0);   ///< [0, inf): "must be >= 0"
inline constexpr Bound fraction = in_range(0.0, 1.0);  ///< [0, 1]
inline constexpr Bound finite = at_least(-std::numeric_limits<double>::infinity());  ///< "must be finite"

/// A value as messages show it: integers in full, other numbers to 6 significant digits.
std::string value_text(double v);
std::string value_text(long long v);
std::string value_text(unsigned long long v);
template <class T>
std::string value_text(T v) {
  static_assert(std::is_arithmetic_v<T>, "a bound applies to numbers");
  if constexpr (std::is_floating_point_v<T>)
    return value_text(static_cast<double>(v));
  else if constexpr (std::is_signed_v<T>)
    return value_text(static_cast<long long>(v));
  else
    return value_text(static_cast<unsigned long long>(v));
}

/// What `bound` says of a value it refuses: "must be positive (got -1)".
template <class T>
std::string refusal(const Bound& bound, T value) {
  return bound.words() + " (got " + value_text(value) + ")";
}

/// A message from its parts, numbers as value_text writes them: text("got ", 3, " < ", 0.5) is "got 3 < 0.5".
template <class... Parts>
std::string text(const Parts&... parts) {
  std::string out;
  const auto append = [&out](const auto& part) {
    using Part = std::decay_t<decltype(part)>;
    if constexpr (std::is_arithmetic_v<Part>)
      out += value_text(part);
    else
      out += part;
  };
  (append(parts), ...);
  return out;
}

/// Walks a config's fields to check them; throws InputError "<what>[.section...]: <key> <problem>", e.g.
/// "pipeline.tsdf: voxel_size must be positive (got -1)".
class Validator {
 public:
  explicit Validator(std::string what) : what_(std::move(what)) {}

  template <class T>
  void field(const std::string&, const T&) {}
  template <class T>
  void field(const std::string& key, const T& value, const Bound& bound) const {
    if (!bound.admits(value)) fail(key, refusal(bound, value));
  }
  template <class T>
  void optional(const std::string&, const std::optional<T>&) {}
  template <class T>
  void optional(const std::string& key, const std::optional<T>& value, const Bound& bound) const {
    if (value) field(key, *value, bound);
  }
  template <class T, std::size_t N>
  void array(const std::string&, const std::array<T, N>&, std::size_t) {}
  template <class T, std::size_t N>
  void array(const std::string& key, const std::array<T, N>& value, std::size_t used,
             const Bound& bound) const {
    for (std::size_t i = 0; i < used && i < N; ++i)
      field(key + "[" + std::to_string(i) + "]", value[i], bound);
  }
  template <class F>
  void section(const std::string& key, F&& visit) const {
    Validator inner(what_ + "." + key);
    visit(inner);
  }
  void comment(const std::string&) {}
  void check(bool ok, const std::string& key, const std::string& problem) const {
    if (!ok) fail(key, problem);
  }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw InputError(what_ + ": " + key + " " + problem);
  }
  std::string what_;
};

/// A value no file sets (another field's copy) that must still keep a bound: checked, never read or written.
template <class Io, class T>
void internal(Io& io, const std::string& key, const T& value, const Bound& bound) {
  io.check(bound.admits(value), key, refusal(bound, value));
}

/// Checks `config` against the bounds that `visit_fields(io, config)` declares; `what` names it in the
/// message.
template <class Config, class Visit>
void validate_fields(const std::string& what, const Config& config, Visit visit_fields) {
  Validator validator(what);
  Config copy = config;  // a visit takes fields by reference, for reading; checking changes none
  visit_fields(validator, copy);
}
/// The same with the config's visit().
template <class Config>
void validate_fields(const std::string& what, const Config& config) {
  validate_fields(what, config, [](Validator& v, Config& c) { visit(v, c); });
}

/// A section used only in some configurations: the Validator checks it only when `used`, while reading and
/// writing visit it always.
template <class Io, class F>
void section_used_if(Io& io, bool used, const std::string& key, F&& visit) {
  if constexpr (std::is_same_v<Io, Validator>)
    if (!used) return;
  io.section(key, std::forward<F>(visit));
}

/// Enumerations travel as their names.
template <class Io, class E, class ToString, class Parse>
void named(Io& io, const std::string& key, E& value, ToString to_name, Parse parse) {
  std::string name = to_name(value);
  io.field(key, name);
  value = parse(name);
}

}  // namespace fdslam
