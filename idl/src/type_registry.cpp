// The process-wide registry of sample types (see type_ops.hpp). It is a shared library of its own
// so that an executable and every plugin it loads see one registry.
#include <mutex>
#include <stdexcept>
#include <string>

#include "avfed/type_ops.hpp"

namespace avfed {

namespace {

struct Registry {
  std::mutex mu;
  std::vector<const TypeOps*> types;
  std::vector<std::string> conflicts;  // "name: hash a vs hash b"
};

Registry& TheRegistry() {
  static Registry r;  // constructed on first use: registrars run during static initialisation
  return r;
}

std::string HexOf(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = digits[v & 15];
  return s;
}

}  // namespace

void RegisterType(const TypeOps& type) {
  Registry& r = TheRegistry();
  std::lock_guard l(r.mu);
  for (const TypeOps* t : r.types) {
    if (std::string_view(t->name) != type.name) continue;
    // The same type linked into two loaded libraries (an in-tree type a plugin reads): one entry.
    if (t->hash != type.hash)
      r.conflicts.push_back(std::string(type.name) + ": hash " + HexOf(t->hash) + " vs " + HexOf(type.hash));
    return;
  }
  r.types.push_back(&type);
}

std::vector<const TypeOps*> AllTypes() {
  Registry& r = TheRegistry();
  std::lock_guard l(r.mu);
  return r.types;
}

const TypeOps* FindType(std::string_view name) {
  Registry& r = TheRegistry();
  std::lock_guard l(r.mu);
  for (const auto& c : r.conflicts)
    if (c.compare(0, name.size() + 1, std::string(name) + ":") == 0)
      throw std::runtime_error(
          "type " + c + ": two loaded libraries were generated from different IDL; rebuild them from the same IDL");
  for (const TypeOps* t : r.types)
    if (name == t->name) return t;
  return nullptr;
}

}  // namespace avfed
