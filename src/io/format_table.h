// Looking up a format in a table of entries that each have a .format and a .name (the readers'
// table, the writers'), or of pointers to such entries. Internal to fleet_io.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "fleet/volume.h"

namespace fleet::io::detail {

template <class Entry>
const Entry& table_entry(const Entry& e) noexcept {
  return e;
}
template <class Entry>
const Entry& table_entry(const Entry* e) noexcept {
  return *e;
}

/// The name of @p f in @p table; "unknown" when no entry has it.
template <class Table, class Format>
const char* name_in(const Table& table, Format f) noexcept {
  for (const auto& e : table)
    if (table_entry(e).format == f) return table_entry(e).name;
  return "unknown";
}

/// The format named @p name in @p table; nothing when no entry has that name.
template <class Format, class Table>
std::optional<Format> format_named(const Table& table, std::string_view name) noexcept {
  for (const auto& e : table)
    if (name == table_entry(e).name) return table_entry(e).format;
  return std::nullopt;
}

/// "a, b, c": every name in @p table.
template <class Table>
std::string names_in(const Table& table) {
  std::string s;
  for (const auto& e : table) s += (s.empty() ? "" : ", ") + std::string(table_entry(e).name);
  return s;
}

/// The format named @p name in @p table.
/// @throw fleet::error "unknown <what> format" listing the known names, when none has it.
template <class Format, class Table>
Format parse_format(const Table& table, std::string_view name, const char* what) {
  if (const auto f = format_named<Format>(table, name)) return *f;
  throw error("fleet: unknown " + std::string(what) + " format '" + std::string(name) +
              "'; known: " + names_in(table));
}

}  // namespace fleet::io::detail
