// Model configs from TOML text in unit tests, read the way a federate's are: through the
// model-config readers on a fedkit::Config view, then the owner's unknown-key check.
#pragma once
#include <string>

#include "avfed/fedkit/scenario.hpp"

namespace avfed::test {

// The view of the dotted table path `table` of `text` ("" = the whole text).
inline fedkit::Config TableOf(const fedkit::Config& root, const std::string& table) {
  fedkit::Config view = root;
  std::size_t start = 0;
  while (start < table.size()) {
    const auto dot = table.find('.', start);
    const std::string part = table.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    view = view.Table(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return view;
}

// read(view of `table`), then every key of that table (and its sub-tables) that nobody read is an
// error (ScenarioError), as for a federate's config table.
template <class Read>
auto ReadChecked(const std::string& text, const std::string& table, Read read) {
  const fedkit::Config root = fedkit::ParseConfigText(text, "test.toml");
  const fedkit::Config view = TableOf(root, table);
  auto out = read(view);
  view.RejectUnknownKeys();
  return out;
}

}  // namespace avfed::test
