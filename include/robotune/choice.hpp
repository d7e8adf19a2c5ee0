#pragma once
//! Closed sets of choices (an integrator, a robust loss, an aggregate over scenarios, ...) as
//! `enum class`es with one table of their names. Text becomes an enum once, where it comes in
//! (a problem file, a CLI option), through `parse_choice`; code below compares enums, and
//! writes `choice_name` where text goes out (JSON, reports). A family that owns a closed set
//! declares its enum and specialises `ChoiceNames` beside it:
//!
//!     enum class Integrator { kRk4, kDopri5 };
//!     template <> struct ChoiceNames<Integrator> {
//!       static constexpr std::array<ChoiceName<Integrator>, 2> kNames{{{Integrator::kRk4, "rk4"}, ...}};
//!     };

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "robotune/error.hpp"

namespace robotune {

template <class E>
struct ChoiceName {
  E value;
  const char* name;
};

//! Specialised for each closed set: `static constexpr std::array<ChoiceName<E>, K> kNames`.
template <class E>
struct ChoiceNames;

//! The name of a choice as problem files, options and outputs write it.
template <class E>
const char* choice_name(E value) {
  for (const ChoiceName<E>& c : ChoiceNames<E>::kNames)
    if (c.value == value) return c.name;
  return "?";  // unreachable for a value of the enum
}

//! Every name of a closed set, in the table's order.
template <class E>
std::vector<std::string> choice_names() {
  std::vector<std::string> out;
  for (const ChoiceName<E>& c : ChoiceNames<E>::kNames) out.emplace_back(c.name);
  return out;
}

//! The choice that `text` names, if any.
template <class E>
std::optional<E> find_choice(std::string_view text) {
  for (const ChoiceName<E>& c : ChoiceNames<E>::kNames)
    if (text == c.name) return c.value;
  return std::nullopt;
}

//! The choice that `text` names; otherwise an Error "`where` = 'text': expected one of: ...".
template <class E>
E parse_choice(std::string_view text, const std::string& where) {
  if (const std::optional<E> e = find_choice<E>(text)) return *e;
  std::string what = where + " = '" + std::string(text) + "': expected one of:";
  for (const ChoiceName<E>& c : ChoiceNames<E>::kNames) what += std::string(" ") + c.name;
  throw Error(what);
}

}  // namespace robotune
