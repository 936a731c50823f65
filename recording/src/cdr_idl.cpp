#include "avfed/mcap/cdr_idl.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "avfed/codec.hpp"

namespace avfed::mcap {

IdlError::IdlError(const std::string& what, int line, int column)
    : std::runtime_error("IDL " + std::to_string(line) + ":" + std::to_string(column) + ": " + what),
      line_(line),
      column_(column) {}

namespace {

constexpr std::size_t kMaxColumns = 1u << 16;

// ---- tokens ----

enum class TokenKind { kIdent, kNumber, kPunct, kEnd };
struct Token {
  TokenKind kind;
  std::string text;
  int line, column;
};

std::vector<Token> Tokenize(std::string_view s) {
  std::vector<Token> out;
  int line = 1, column = 1;
  std::size_t i = 0;
  auto advance = [&](std::size_t k) {
    for (std::size_t j = 0; j < k && i < s.size(); ++j, ++i) {
      if (s[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
  };
  while (i < s.size()) {
    const char c = s[i];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      advance(1);
    } else if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') advance(1);
    } else if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      const std::size_t end = s.find("*/", i + 2);
      if (end == std::string_view::npos) throw IdlError("unterminated comment", line, column);
      advance(end + 2 - i);
    } else if (c == '#' && (out.empty() || out.back().line != line)) {  // preprocessor line: skipped
      while (i < s.size() && s[i] != '\n') advance(1);
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = i;
      const int l = line, col = column;
      while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) advance(1);
      out.push_back({TokenKind::kIdent, std::string(s.substr(start, i - start)), l, col});
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      const std::size_t start = i;
      const int l = line, col = column;
      while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])))) advance(1);
      out.push_back({TokenKind::kNumber, std::string(s.substr(start, i - start)), l, col});
    } else if (c == ':' && i + 1 < s.size() && s[i + 1] == ':') {
      out.push_back({TokenKind::kPunct, "::", line, column});
      advance(2);
    } else if (c == '"') {  // string literal (annotation arguments): kept as one token
      const int l = line, col = column;
      const std::size_t start = i;
      advance(1);
      while (i < s.size() && s[i] != '"') advance(s[i] == '\\' ? 2 : 1);
      if (i >= s.size()) throw IdlError("unterminated string literal", l, col);
      advance(1);
      out.push_back({TokenKind::kPunct, std::string(s.substr(start, i - start)), l, col});
    } else {
      out.push_back({TokenKind::kPunct, std::string(1, c), line, column});
      advance(1);
    }
  }
  out.push_back({TokenKind::kEnd, "", line, column});
  return out;
}

// ---- type model ----

struct TypeRef {
  // Exactly one of: primitive leaf, string (leaf kString), named type (struct/enum/typedef).
  std::optional<CdrLeaf> leaf;
  std::string named;  // fully scoped
  std::vector<std::uint64_t> dims;
};

struct Member {
  std::string name;
  TypeRef type;
};

struct StructDef {
  std::vector<Member> members;
};

struct EnumDef {
  std::uint32_t count = 0;
};

struct Library {
  std::map<std::string, StructDef> structs;
  std::map<std::string, EnumDef> enums;
  std::map<std::string, TypeRef> typedefs;
  std::map<std::string, std::int64_t> consts;
  bool Known(const std::string& n) const { return structs.count(n) || enums.count(n) || typedefs.count(n); }
};

class Parser {
 public:
  explicit Parser(std::string_view text) : tokens_(Tokenize(text)) {}

  Library Run() {
    while (Peek().kind != TokenKind::kEnd) Definition();
    return std::move(lib_);
  }

 private:
  const Token& Peek(std::size_t k = 0) const { return tokens_[std::min(pos_ + k, tokens_.size() - 1)]; }
  const Token& Next() {
    const Token& t = Peek();
    if (pos_ < tokens_.size() - 1) ++pos_;
    return t;
  }
  [[noreturn]] void Fail(const std::string& what, const Token& at) const {
    throw IdlError(what + (at.kind == TokenKind::kEnd ? " (at end of text)" : " (at '" + at.text + "')"), at.line,
                   at.column);
  }
  void Expect(const char* text) {
    if (Peek().text != text) Fail(std::string("expected '") + text + "'", Peek());
    Next();
  }
  std::string Ident() {
    if (Peek().kind != TokenKind::kIdent) Fail("expected an identifier", Peek());
    return Next().text;
  }
  std::string Scoped(const std::string& name) const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s + name;
  }

  // Annotations: @name or @name(...). Returns the names seen.
  std::vector<std::string> Annotations() {
    std::vector<std::string> names;
    while (Peek().text == "@") {
      Next();
      std::string name = Ident();
      while (Peek().text == "::") {
        Next();
        name = Ident();
      }
      if (Peek().text == "(") {
        int depth = 0;
        do {
          const Token& t = Next();
          if (t.kind == TokenKind::kEnd) Fail("unterminated annotation", t);
          if (t.text == "(") ++depth;
          if (t.text == ")") --depth;
        } while (depth > 0);
      }
      names.push_back(name);
    }
    return names;
  }

  void Definition() {
    const std::vector<std::string> annotations = Annotations();
    const Token& t = Peek();
    if (t.kind != TokenKind::kIdent) Fail("expected a definition", t);
    if (t.text == "module") {
      Next();
      scope_.push_back(Ident());
      Expect("{");
      while (Peek().text != "}") {
        if (Peek().kind == TokenKind::kEnd) Fail("module not closed", Peek());
        Definition();
      }
      Next();
      Expect(";");
      scope_.pop_back();
    } else if (t.text == "struct") {
      Next();
      for (const auto& a : annotations)
        if (a == "mutable") Fail("@mutable structs are not supported (parameter-list CDR)", t);
      Struct();
    } else if (t.text == "enum") {
      Next();
      Enum();
    } else if (t.text == "const") {
      Next();
      Const();
    } else if (t.text == "typedef") {
      Next();
      const Token& at = Peek();
      TypeRef base = Type();
      const std::string name = Ident();
      base.dims = Dims(base.dims);
      if (lib_.Known(Scoped(name))) Fail("'" + name + "' defined twice", at);
      lib_.typedefs[Scoped(name)] = base;
      Expect(";");
    } else if (t.text == "union" || t.text == "bitmask" || t.text == "bitset") {
      Fail("'" + t.text + "' is not supported", t);
    } else {
      Fail("expected module, struct, enum, const or typedef", t);
    }
  }

  void Struct() {
    const Token& name_token = Peek();
    const std::string name = Scoped(Ident());
    if (Peek().text == ";") {  // forward declaration
      Next();
      return;
    }
    StructDef def;
    if (Peek().text == ":") {
      Next();
      const Token& at = Peek();
      const std::string base = Resolve(ScopedName(), at);
      auto it = lib_.structs.find(base);
      if (it == lib_.structs.end()) Fail("base '" + base + "' is not a struct", at);
      def.members = it->second.members;
    }
    Expect("{");
    while (Peek().text != "}") {
      if (Peek().kind == TokenKind::kEnd) Fail("struct not closed", Peek());
      for (const auto& a : Annotations())
        if (a == "optional" || a == "external") Fail("@" + a + " members are not supported", Peek());
      TypeRef type = Type();
      while (true) {
        Member m;
        m.name = Ident();
        m.type = type;
        m.type.dims = Dims(type.dims);
        def.members.push_back(std::move(m));
        if (Peek().text == ",") {
          Next();
          continue;
        }
        Expect(";");
        break;
      }
    }
    Next();
    Expect(";");
    if (lib_.Known(name)) Fail("'" + name + "' defined twice", name_token);
    lib_.structs[name] = std::move(def);
  }

  void Enum() {
    const Token& name_token = Peek();
    const std::string name = Scoped(Ident());
    Expect("{");
    EnumDef def;
    while (true) {
      Annotations();
      Ident();
      def.count += 1;
      if (Peek().text == ",") {
        Next();
        if (Peek().text == "}") break;
        continue;
      }
      break;
    }
    Expect("}");
    Expect(";");
    if (lib_.Known(name)) Fail("'" + name + "' defined twice", name_token);
    lib_.enums[name] = def;
  }

  void Const() {
    Type();  // the value is what matters for array bounds
    const std::string name = Ident();
    Expect("=");
    const std::int64_t v = IntegerValue();
    Expect(";");
    lib_.consts[Scoped(name)] = v;
  }

  std::int64_t IntegerValue() {
    const Token& t = Next();
    if (t.kind == TokenKind::kNumber) {
      std::int64_t v = 0;
      std::string_view s = t.text;
      int base = 10;
      if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        base = 16;
        s.remove_prefix(2);
      }
      const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v, base);
      if (ec != std::errc() || p != s.data() + s.size()) Fail("bad integer literal", t);
      return v;
    }
    if (t.kind == TokenKind::kIdent) {
      --pos_;
      const Token& at = Peek();
      std::string n = ScopedName();
      for (std::size_t k = scope_.size() + 1; k-- > 0;) {
        std::string c;
        for (std::size_t j = 0; j < k; ++j) c += scope_[j] + "::";
        c += n;
        auto it = lib_.consts.find(c);
        if (it != lib_.consts.end()) return it->second;
      }
      Fail("unknown constant '" + n + "'", at);
    }
    Fail("expected an integer", t);
  }

  std::vector<std::uint64_t> Dims(std::vector<std::uint64_t> inner) {
    std::vector<std::uint64_t> outer;
    while (Peek().text == "[") {
      const Token& at = Next();
      const std::int64_t n = IntegerValue();
      if (n <= 0 || n > static_cast<std::int64_t>(kMaxColumns))
        Fail("array bound outside 1.." + std::to_string(kMaxColumns), at);
      outer.push_back(static_cast<std::uint64_t>(n));
      Expect("]");
    }
    // A typedef'd array used with more dimensions: declared dims come first (outermost).
    outer.insert(outer.end(), inner.begin(), inner.end());
    return outer;
  }

  std::string ScopedName() {
    std::string n;
    if (Peek().text == "::") Next();
    n = Ident();
    while (Peek().text == "::") {
      Next();
      n += "::" + Ident();
    }
    return n;
  }

  std::string Resolve(const std::string& n, const Token& at) const {
    for (std::size_t k = scope_.size() + 1; k-- > 0;) {
      std::string c;
      for (std::size_t j = 0; j < k; ++j) c += scope_[j] + "::";
      c += n;
      if (lib_.Known(c)) return c;
    }
    Fail("unknown type '" + n + "'", at);
  }

  TypeRef Type() {
    const Token& t = Peek();
    if (t.kind != TokenKind::kIdent && t.text != "::") Fail("expected a type", t);
    TypeRef r;
    auto leaf = [&](CdrLeafKind k) {
      CdrLeaf l;
      l.kind = k;
      r.leaf = l;
    };
    const std::string& w = t.text;
    if (w == "unsigned") {
      Next();
      const Token& u = Next();
      if (u.text == "short")
        leaf(CdrLeafKind::kUInt16);
      else if (u.text == "long" && Peek().text == "long") {
        Next();
        leaf(CdrLeafKind::kUInt64);
      } else if (u.text == "long")
        leaf(CdrLeafKind::kUInt32);
      else
        Fail("expected short or long after unsigned", u);
      return r;
    }
    if (w == "long") {
      Next();
      if (Peek().text == "long") {
        Next();
        leaf(CdrLeafKind::kInt64);
      } else if (Peek().text == "double") {
        Fail("long double is not supported", Peek());
      } else {
        leaf(CdrLeafKind::kInt32);
      }
      return r;
    }
    static const std::map<std::string, CdrLeafKind> kSimple = {
        {"boolean", CdrLeafKind::kBool},  {"octet", CdrLeafKind::kUInt8},   {"char", CdrLeafKind::kChar},
        {"short", CdrLeafKind::kInt16},   {"float", CdrLeafKind::kFloat},   {"double", CdrLeafKind::kDouble},
        {"int8", CdrLeafKind::kInt8},     {"uint8", CdrLeafKind::kUInt8},   {"int16", CdrLeafKind::kInt16},
        {"uint16", CdrLeafKind::kUInt16}, {"int32", CdrLeafKind::kInt32},   {"uint32", CdrLeafKind::kUInt32},
        {"int64", CdrLeafKind::kInt64},   {"uint64", CdrLeafKind::kUInt64},
    };
    if (auto it = kSimple.find(w); it != kSimple.end()) {
      Next();
      leaf(it->second);
      return r;
    }
    if (w == "string") {
      Next();
      CdrLeaf l;
      l.kind = CdrLeafKind::kString;
      if (Peek().text == "<") {
        Next();
        const Token& at = Peek();
        const std::int64_t n = IntegerValue();
        if (n <= 0 || n > 0x7FFFFFFF) Fail("string bound out of range", at);
        l.string_bound = static_cast<std::uint32_t>(n);
        Expect(">");
      }
      r.leaf = l;
      return r;
    }
    if (w == "sequence" || w == "wstring" || w == "wchar" || w == "map" || w == "any" || w == "fixed")
      Fail("'" + w + "' is not supported: it has no fixed column layout", t);
    r.named = Resolve(ScopedName(), t);
    return r;
  }

  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  std::vector<std::string> scope_;
  Library lib_;
};

// ---- flattening ----

class Flattener {
 public:
  Flattener(const Library& lib, std::vector<std::string>& names, std::vector<CdrLeaf>& leaves)
      : lib_(lib), names_(names), leaves_(leaves) {}

  void Type(const TypeRef& t, const std::string& prefix, std::size_t dim = 0) {
    if (dim < t.dims.size()) {
      for (std::uint64_t i = 0; i < t.dims[dim]; ++i) Type(t, prefix + "[" + std::to_string(i) + "]", dim + 1);
      return;
    }
    if (t.leaf) {
      Leaf(*t.leaf, prefix);
      return;
    }
    Named(t.named, prefix);
  }

  void Named(const std::string& name, const std::string& prefix) {
    if (auto e = lib_.enums.find(name); e != lib_.enums.end()) {
      CdrLeaf l;
      l.kind = CdrLeafKind::kEnum;
      l.enum_count = e->second.count;
      Leaf(l, prefix);
      return;
    }
    if (auto td = lib_.typedefs.find(name); td != lib_.typedefs.end()) {
      if (!active_.insert(name).second) throw IdlError("typedef '" + name + "' refers to itself", 0, 0);
      Type(td->second, prefix);
      active_.erase(name);
      return;
    }
    auto s = lib_.structs.find(name);
    if (s == lib_.structs.end()) throw IdlError("type '" + name + "' is not defined", 0, 0);
    if (!active_.insert(name).second) throw IdlError("struct '" + name + "' contains itself", 0, 0);
    for (const Member& m : s->second.members) Type(m.type, prefix.empty() ? m.name : prefix + "." + m.name);
    active_.erase(name);
  }

 private:
  void Leaf(const CdrLeaf& l, const std::string& name) {
    if (leaves_.size() >= kMaxColumns)
      throw IdlError("type flattens to more than " + std::to_string(kMaxColumns) + " columns", 0, 0);
    names_.push_back(name.empty() ? "value" : name);
    leaves_.push_back(l);
  }
  const Library& lib_;
  std::vector<std::string>& names_;
  std::vector<CdrLeaf>& leaves_;
  std::set<std::string> active_;
};

std::size_t LeafSize(CdrLeafKind k) {
  switch (k) {
    case CdrLeafKind::kBool:
    case CdrLeafKind::kInt8:
    case CdrLeafKind::kUInt8:
    case CdrLeafKind::kChar:
      return 1;
    case CdrLeafKind::kInt16:
    case CdrLeafKind::kUInt16:
      return 2;
    case CdrLeafKind::kInt32:
    case CdrLeafKind::kUInt32:
    case CdrLeafKind::kFloat:
    case CdrLeafKind::kEnum:
    case CdrLeafKind::kString:
      return 4;
    case CdrLeafKind::kInt64:
    case CdrLeafKind::kUInt64:
    case CdrLeafKind::kDouble:
      return 8;
  }
  return 1;
}

template <class T>
void AppendNumber(std::string& out, T v) {
  char buf[64];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.assign(buf, ec == std::errc() ? p : buf);
}

}  // namespace

CdrSchema CdrSchema::Parse(std::string_view idl_text, std::string_view root_type) {
  Parser parser(idl_text);
  const Library lib = parser.Run();
  std::string root(root_type);
  if (root.rfind("::", 0) == 0) root.erase(0, 2);
  if (!lib.structs.count(root) && !lib.enums.count(root) && !lib.typedefs.count(root))
    throw IdlError("the IDL text does not define the schema's type '" + root + "'", 0, 0);
  CdrSchema s;
  Flattener f(lib, s.names_, s.leaves_);
  f.Named(root, "");
  return s;
}

void CdrSchema::DecodeToText(std::span<const std::uint8_t> payload, std::vector<std::string>& out) const {
  const std::uint8_t* p = payload.data();
  const std::size_t n = payload.size();
  if (n < 4) throw CdrError("CDR payload shorter than its 4-byte encapsulation header", 0);
  if (p[0] != 0x00) throw CdrError("unsupported encapsulation identifier", 0);
  bool little = false;
  std::size_t max_align = 8;
  switch (p[1]) {
    case 0x00:
      little = false;
      break;  // CDR_BE
    case 0x01:
      little = true;
      break;  // CDR_LE
    case 0x06:
      little = false;
      max_align = 4;
      break;  // PLAIN_CDR2_BE
    case 0x07:
      little = true;
      max_align = 4;
      break;  // PLAIN_CDR2_LE
    default:
      throw CdrError("unsupported encapsulation identifier 00 " + std::to_string(p[1]), 0);
  }
  out.resize(leaves_.size());
  std::size_t pos = 4;
  auto need = [&](std::size_t k, std::size_t column) {
    if (pos > n || n - pos < k) throw CdrError("CDR payload ends inside field '" + names_[column] + "'", pos);
  };
  auto load = [&](std::size_t k) {
    std::uint64_t v = 0;
    if (little) {
      for (std::size_t i = k; i-- > 0;) v = (v << 8) | p[pos + i];
    } else {
      for (std::size_t i = 0; i < k; ++i) v = (v << 8) | p[pos + i];
    }
    pos += k;
    return v;
  };
  for (std::size_t c = 0; c < leaves_.size(); ++c) {
    const CdrLeaf& leaf = leaves_[c];
    const std::size_t size = LeafSize(leaf.kind);
    const std::size_t align = std::min(size, max_align);
    pos += (align - (pos - 4) % align) % align;
    need(size, c);
    std::string& text = out[c];
    switch (leaf.kind) {
      case CdrLeafKind::kBool: {
        const std::uint64_t v = load(1);
        if (v > 1) throw CdrError("field '" + names_[c] + "': boolean is not 0 or 1", pos - 1);
        text = v ? "1" : "0";
        break;
      }
      case CdrLeafKind::kInt8:
        AppendNumber(text, static_cast<std::int8_t>(load(1)));
        break;
      case CdrLeafKind::kUInt8:
        AppendNumber(text, static_cast<std::uint8_t>(load(1)));
        break;
      case CdrLeafKind::kChar:
        text.assign(1, static_cast<char>(load(1)));
        break;
      case CdrLeafKind::kInt16:
        AppendNumber(text, static_cast<std::int16_t>(load(2)));
        break;
      case CdrLeafKind::kUInt16:
        AppendNumber(text, static_cast<std::uint16_t>(load(2)));
        break;
      case CdrLeafKind::kInt32:
        AppendNumber(text, static_cast<std::int32_t>(load(4)));
        break;
      case CdrLeafKind::kUInt32:
        AppendNumber(text, static_cast<std::uint32_t>(load(4)));
        break;
      case CdrLeafKind::kInt64:
        AppendNumber(text, static_cast<std::int64_t>(load(8)));
        break;
      case CdrLeafKind::kUInt64:
        AppendNumber(text, load(8));
        break;
      case CdrLeafKind::kFloat: {
        const auto bits = static_cast<std::uint32_t>(load(4));
        float f;
        std::memcpy(&f, &bits, 4);
        AppendNumber(text, f);
        break;
      }
      case CdrLeafKind::kDouble: {
        const std::uint64_t bits = load(8);
        double d;
        std::memcpy(&d, &bits, 8);
        AppendNumber(text, d);
        break;
      }
      case CdrLeafKind::kEnum: {
        const std::size_t at = pos;
        const auto v = static_cast<std::int32_t>(load(4));
        if (v < 0 || static_cast<std::uint32_t>(v) >= leaf.enum_count)
          throw CdrError("field '" + names_[c] + "': enumerator " + std::to_string(v) + " out of range", at);
        AppendNumber(text, v);
        break;
      }
      case CdrLeafKind::kString: {
        const std::size_t at = pos;
        const auto len = static_cast<std::uint32_t>(load(4));
        if (len == 0 || (leaf.string_bound != 0 && len > leaf.string_bound + 1))
          throw CdrError("field '" + names_[c] + "': string length " + std::to_string(len) + " outside 1.." +
                             (leaf.string_bound ? std::to_string(leaf.string_bound + 1) : std::string("payload")),
                         at);
        need(len, c);
        if (p[pos + len - 1] != 0) throw CdrError("field '" + names_[c] + "': string not NUL-terminated", pos);
        text.assign(reinterpret_cast<const char*>(p + pos), len - 1);
        pos += len;
        break;
      }
    }
  }
}

}  // namespace avfed::mcap
