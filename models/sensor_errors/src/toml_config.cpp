#include "avfed/models/toml_config.hpp"

#include <sstream>

namespace avfed::models::cfg {

std::string Join(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  if (key.empty()) return std::string(path);
  return std::string(path) + "." + std::string(key);
}

void Fail(std::string_view path, std::string_view key, std::string_view msg) {
  throw ConfigError(Join(path, key) + ": " + std::string(msg));
}

void RejectUnknownKeys(const toml::table& t, std::string_view path, std::initializer_list<std::string_view> known) {
  for (auto&& [k, v] : t) {
    bool ok = false;
    for (auto name : known) ok = ok || (k.str() == name);
    if (!ok) Fail(path, k.str(), "unknown key");
  }
}

double GetDouble(const toml::table& t, std::string_view path, std::string_view key, double def) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return def;
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) return *v;
  Fail(path, key, "must be a number");
}

double GetNonNegative(const toml::table& t, std::string_view path, std::string_view key, double def) {
  const double v = GetDouble(t, path, key, def);
  if (!(v >= 0.0)) {
    std::ostringstream os;
    os << "must be >= 0 (got " << v << ")";
    Fail(path, key, os.str());
  }
  return v;
}

bool GetBool(const toml::table& t, std::string_view path, std::string_view key, bool def) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return def;
  if (auto v = n->value<bool>(); v && n->is_boolean()) return *v;
  Fail(path, key, "must be true or false");
}

std::string GetString(const toml::table& t, std::string_view path, std::string_view key, std::string_view def) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::string(def);
  if (auto v = n->value<std::string>(); v && n->is_string()) return *v;
  Fail(path, key, "must be a string");
}

void GetVector(const toml::table& t, std::string_view path, std::string_view key, double* out, std::size_t n,
               bool non_negative) {
  const toml::node* node = t.get(key);
  if (node == nullptr) return;
  auto check = [&](double v) {
    if (non_negative && !(v >= 0.0)) {
      std::ostringstream os;
      os << "must be >= 0 (got " << v << ")";
      Fail(path, key, os.str());
    }
    return v;
  };
  if (node->is_integer() || node->is_floating_point()) {
    const double v = check(*node->value<double>());
    for (std::size_t i = 0; i < n; ++i) out[i] = v;
    return;
  }
  if (const toml::array* a = node->as_array()) {
    if (a->size() != n) Fail(path, key, "must be a number or an array of " + std::to_string(n) + " numbers");
    for (std::size_t i = 0; i < n; ++i) {
      const toml::node& e = *a->get(i);
      if (!(e.is_integer() || e.is_floating_point())) Fail(path, key, "array elements must be numbers");
      out[i] = check(*e.value<double>());
    }
    return;
  }
  Fail(path, key, "must be a number or an array of " + std::to_string(n) + " numbers");
}

ErrorModel GetErrorModel(const toml::table& t, std::string_view path) {
  const std::string m = GetString(t, path, "model", "perfect");
  if (m == "perfect") return ErrorModel::kPerfect;
  if (m == "error") return ErrorModel::kError;
  Fail(path, "model", "unknown model '" + m + "' (expected \"perfect\" or \"error\")");
}

const toml::table& SubTable(const toml::table& t, std::string_view path, std::string_view key) {
  static const toml::table kEmpty;
  const toml::node* n = t.get(key);
  if (n == nullptr) return kEmpty;
  if (const toml::table* sub = n->as_table()) return *sub;
  Fail(path, key, "must be a table");
}

}  // namespace avfed::models::cfg
