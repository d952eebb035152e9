#pragma once
// The names of an enum as written in configuration files: the hook through which the strict
// config reader (core/config_io.h) reads, writes and documents fields of an enum type it does
// not know. A folder that owns an enum specialises EnumNames next to it, e.g.
//
//   template <>
//   struct core::EnumNames<Colour> {
//     static constexpr const char* kNoun = "colour";  // "unknown colour 'x' (expected ...)"
//     static constexpr const char* kType = "colour";  // the type column of the reference
//     static std::string_view Name(Colour c);
//     static std::optional<Colour> Parse(std::string_view name);
//     static std::string AllNames();                   // "red, green, blue"
//   };
//
// Only this declaration lives here, so the enum's header need not include yaml-cpp.
#include <concepts>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace lagr::core {

template <class E>
struct EnumNames;  // specialised per enum type; no primary definition

/// An enum type whose names EnumNames<E> gives.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e, std::string_view s) {
  { EnumNames<E>::kNoun } -> std::convertible_to<const char*>;
  { EnumNames<E>::kType } -> std::convertible_to<const char*>;
  { EnumNames<E>::Name(e) } -> std::convertible_to<std::string_view>;
  { EnumNames<E>::Parse(s) } -> std::same_as<std::optional<E>>;
  { EnumNames<E>::AllNames() } -> std::convertible_to<std::string>;
};

}  // namespace lagr::core
