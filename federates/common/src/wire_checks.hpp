// Validation of clock-protocol messages before any field is used: a message from the wire may come
// from another build, a bug or a hostile peer. Strings must be terminated within their IDL bound,
// enums and booleans must hold one of their values (checked over every field through the generated
// VisitFields, so no field list is kept here), counts must fit their arrays and instants their
// ranges. Each check returns what is wrong ("" when the message is well formed).
#pragma once
#include <array>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "avfed/clock.hpp"

namespace avfed::fedkit::wire {

inline constexpr int kMaxPorts = 32;            // PortDecl ports[32], PortPlan ports[32]: per message
inline constexpr int kMaxDeclaredPorts = 1024;  // a federate's ports in all (port_total)
inline constexpr int kMaxCatalogEntries = 32;   // CatalogEntry entries[32]
inline constexpr int kMaxCatalogTopics = 4096;  // a catalog's total_count

// Up to its bound, with anything unprintable as '?': safe to print from a malformed message.
template <std::size_t N>
std::string Printable(const BoundedString<N>& s) {
  std::string out(s.view());
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return out;
}

template <std::size_t N>
bool Terminated(const BoundedString<N>& s) {
  return s.data[N] == '\0';
}

// Visits every field of a generated message; remembers the first one that holds a value its
// type does not have.
class FieldCheck {
 public:
  template <class T>
  void operator()(const char* name, const T& x) {
    if (!problem_.empty()) return;
    Push({name, -1});
    Field(x);
    --depth_;
  }
  const std::string& problem() const { return problem_; }

 private:
  struct Step {
    const char* name;
    int index;
  };
  // A fixed stack (generated messages nest a few levels): checking a message allocates nothing
  // unless it is malformed.
  void Push(Step s) {
    if (depth_ < kMaxDepth) path_[depth_] = s;
    ++depth_;
  }
  std::string Path() const {
    std::string s;
    for (int k = 0; k < depth_ && k < kMaxDepth; ++k) {
      const Step& p = path_[static_cast<std::size_t>(k)];
      if (p.name) s += (s.empty() ? "" : ".") + std::string(p.name);
      if (p.index >= 0) s += "[" + std::to_string(p.index) + "]";
    }
    return s;
  }
  template <std::size_t N>
  void Field(const BoundedString<N>& s) {
    if (!Terminated(s))
      problem_ = "string '" + Path() + "' is not terminated within its bound of " + std::to_string(N) + " characters";
  }
  template <class T, std::size_t N>
  void Field(const T (&a)[N]) {
    for (std::size_t k = 0; k < N && problem_.empty(); ++k) {
      Push({nullptr, static_cast<int>(k)});
      Field(a[k]);
      --depth_;
    }
  }
  void Field(const bool& b) {
    unsigned char v;
    std::memcpy(&v, &b, 1);  // a byte other than 0 or 1 is not a bool: read it as a byte
    if (v > 1) problem_ = "boolean '" + Path() + "' holds " + std::to_string(v);
  }
  template <class T>
  requires std::is_enum_v<T>
  void Field(const T& e) {
    if (std::string_view(msg::ToString(e)) == "?")
      problem_ = "'" + Path() + "' holds " + std::to_string(static_cast<std::int64_t>(e)) + ", not a value of its enum";
  }
  template <class T>
  requires std::is_arithmetic_v<T>
  void Field(const T&) {}
  template <class T>
  requires std::is_class_v<T>
  void Field(const T& x) { VisitFields(*this, x); }

  static constexpr int kMaxDepth = 8;
  std::array<Step, kMaxDepth> path_{};
  int depth_ = 0;
  std::string problem_;
};

template <class M>
std::string FieldProblem(const M& m) {
  FieldCheck c;
  VisitFields(c, m);
  return c.problem();
}

std::string JoinProblem(const msg::Join& j);
std::string ControlProblem(const msg::Control& c);
std::string ProgressProblem(const msg::Progress& p);
std::string CatalogProblem(const msg::TopicCatalog& c);

}  // namespace avfed::fedkit::wire
