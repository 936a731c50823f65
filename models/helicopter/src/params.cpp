#include "avfed/models/helicopter/params.hpp"

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <toml++/toml.h>

#include "avfed/models/random.hpp"

namespace avfed::models::helicopter {

struct ParameterFile::Impl {
  toml::table table;
};

ParameterFile ParameterFile::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParameterError("cannot open parameter file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), path);
}

ParameterFile ParameterFile::Parse(std::string_view text, const std::string& name) {
  ParameterFile f;
  f.name_ = name;
  f.hash_ = avfed::models::StableHash(text);
  try {
    f.impl_ = std::make_unique<Impl>(Impl{toml::parse(text, name)});
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << name << ": " << e.description() << " at line " << e.source().begin.line;
    throw ParameterError(os.str());
  }
  return f;
}

ParameterFile::~ParameterFile() = default;
ParameterFile::ParameterFile(ParameterFile&&) noexcept = default;
ParameterFile& ParameterFile::operator=(ParameterFile&&) noexcept = default;

namespace {
const toml::node* Entry(const toml::table& t, std::string_view key, const std::string& file) {
  auto node = t.at_path(key);
  if (!node) throw ParameterError(file + ": missing parameter '" + std::string(key) + "'");
  if (const auto* tbl = node.as_table()) {
    const toml::node* v = tbl->get("value");
    if (!v) throw ParameterError(file + ": parameter '" + std::string(key) + "' has no 'value'");
    return v;
  }
  return node.node();
}
}  // namespace

bool ParameterFile::Has(std::string_view key) const { return static_cast<bool>(impl_->table.at_path(key)); }

double ParameterFile::Number(std::string_view key) const {
  const toml::node* v = Entry(impl_->table, key, name_);
  if (auto d = v->value<double>()) return *d;
  throw ParameterError(name_ + ": parameter '" + std::string(key) + "' is not a number");
}

std::vector<double> ParameterFile::Numbers(std::string_view key) const {
  const toml::node* v = Entry(impl_->table, key, name_);
  const auto* arr = v->as_array();
  if (!arr) throw ParameterError(name_ + ": parameter '" + std::string(key) + "' is not an array");
  std::vector<double> out;
  for (const auto& e : *arr) {
    auto d = e.value<double>();
    if (!d) throw ParameterError(name_ + ": parameter '" + std::string(key) + "' has a non-numeric element");
    out.push_back(*d);
  }
  return out;
}

bool ParameterFile::Flag(std::string_view key) const {
  const toml::node* v = Entry(impl_->table, key, name_);
  if (auto b = v->value<bool>()) return *b;
  throw ParameterError(name_ + ": parameter '" + std::string(key) + "' is not a boolean");
}

std::string ParameterFile::Text(std::string_view key) const {
  const toml::node* v = Entry(impl_->table, key, name_);
  if (auto t = v->value<std::string>()) return *t;
  throw ParameterError(name_ + ": parameter '" + std::string(key) + "' is not a string");
}

std::string HashHex(std::uint64_t h) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace avfed::models::helicopter
