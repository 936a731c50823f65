#!/usr/bin/env python3
"""avfed IDL generator: the IDL is the only list of fields.

Reads the restricted OMG IDL subset avfed uses (modules, enums, integer consts,
@final structs of primitives, bounded strings, fixed arrays and nested structs)
and writes, for one IDL file:
  <plain>/<dir>/<base>.hpp        plain C++ structs in namespace avfed::msg, field
                                  visitors, XCDR1 codec and TypeTraits (no DDS header)
  <plain>/<dir>/<base>_types.cpp  the codec bodies
  <cyclone>/<dir>/<base>_cyclone.cpp
                                  layout checks against idlc's C structs (the plain
                                  structs are layout-identical so Cyclone writes and
                                  takes them in place) and the descriptor accessors.
Anything outside the subset is an error naming file:line, so an IDL that one
vendor's generator would treat differently never reaches the build.
"""
import argparse
import os
import re
import sys

PRIMITIVES = {
    # idl name: (c++ type, size/alignment, cdr op suffix)
    "boolean": ("bool", 1),
    "octet": ("std::uint8_t", 1),
    "char": ("char", 1),
    "short": ("std::int16_t", 2),
    "unsigned short": ("std::uint16_t", 2),
    "long": ("std::int32_t", 4),
    "unsigned long": ("std::uint32_t", 4),
    "long long": ("std::int64_t", 8),
    "unsigned long long": ("std::uint64_t", 8),
    "float": ("float", 4),
    "double": ("double", 8),
}


class IdlError(Exception):
    pass


def fnv1a64(text):
    h = 0xCBF29CE484222325
    for b in text.encode():
        h ^= b
        h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


TOKEN_RE = re.compile(r"""
    (?P<ws>[ \t\r]+) |
    (?P<nl>\n) |
    (?P<lcomment>//[^\n]*) |
    (?P<bcomment>/\*.*?\*/) |
    (?P<include>\#include[ \t]*"[^"]+") |
    (?P<pragma>\#[^\n]*) |
    (?P<ident>[A-Za-z_][A-Za-z0-9_]*) |
    (?P<number>0x[0-9A-Fa-f]+|[0-9]+) |
    (?P<scope>::) |
    (?P<punct>[{}();,<>\[\]=@:-])
""", re.VERBOSE | re.DOTALL)


def tokenize(path, text):
    tokens = []
    pos, line = 0, 1
    while pos < len(text):
        m = TOKEN_RE.match(text, pos)
        if not m:
            raise IdlError(f"{path}:{line}: unexpected character {text[pos]!r}")
        kind = m.lastgroup
        value = m.group(kind)
        if kind in ("ident", "number", "scope", "punct", "include"):
            tokens.append((kind, value, line))
        line += value.count("\n")
        pos = m.end()
    tokens.append(("eof", "", line))
    return tokens


class Enum:
    def __init__(self, scoped, enumerators, line, path):
        self.scoped, self.enumerators, self.line, self.path = scoped, enumerators, line, path


class Struct:
    def __init__(self, scoped, members, line, path):
        self.scoped, self.members, self.line, self.path = scoped, members, line, path


class Member:
    def __init__(self, type_, name, dims, line):
        self.type, self.name, self.dims, self.line = type_, name, dims, line


class Parser:
    def __init__(self, root, include_dirs=()):
        self.root = root
        # Where `#include "x.idl"` is looked up: this file set's root first, then the others
        # (an out-of-tree IDL includes avfed/stamp.idl from the installed SDK).
        self.search = [root] + [os.path.abspath(d) for d in include_dirs]
        self.types = {}        # scoped name -> Enum/Struct
        self.consts = {}
        self.order = []        # definitions in declaration order, with their file
        self.parsed = set()
        self.includes = {}     # file -> list of included files

    def parse_file(self, path):
        path = os.path.abspath(path)
        if path in self.parsed:
            return
        self.parsed.add(path)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        self.includes[path] = []
        self.path = path
        self.toks = tokenize(path, text)
        self.i = 0
        saved = (self.toks, self.i, self.path)
        self.parse_definitions([], top=True)
        self.toks, self.i, self.path = saved

    def relative(self, path):
        """The include-style name of an IDL file: relative to the search root that holds it."""
        for d in self.search:
            if os.path.commonpath([d, path]) == d:
                return os.path.relpath(path, d)
        return os.path.basename(path)

    # token helpers
    def peek(self, k=0):
        return self.toks[self.i + k]

    def next(self):
        t = self.toks[self.i]
        self.i += 1
        return t

    def error(self, msg, line=None):
        raise IdlError(f"{self.path}:{line or self.peek()[2]}: {msg}")

    def expect(self, value):
        t = self.next()
        if t[1] != value:
            self.error(f"expected '{value}', found '{t[1]}'", t[2])
        return t

    def ident(self):
        t = self.next()
        if t[0] != "ident":
            self.error(f"expected an identifier, found '{t[1]}'", t[2])
        return t[1]

    def parse_definitions(self, scope, top=False):
        while True:
            kind, value, line = self.peek()
            if kind == "eof":
                if not top:
                    self.error("unexpected end of file inside a module")
                return
            if value == "}" and not top:
                return
            if kind == "include":
                inc = value.split('"')[1]
                found = [os.path.join(d, inc) for d in self.search if os.path.exists(os.path.join(d, inc))]
                if not found:
                    self.error(f"included file '{inc}' not found under {', '.join(self.search)}")
                inc_path = found[0]
                self.next()
                self.includes[self.path].append(os.path.abspath(inc_path))
                saved = (self.toks, self.i, self.path)
                self.parse_file(inc_path)
                self.toks, self.i, self.path = saved
                continue
            annotations = []
            while self.peek()[1] == "@":
                self.next()
                annotations.append(self.ident())
            kw = self.ident()
            if kw == "module":
                name = self.ident()
                self.expect("{")
                self.parse_definitions(scope + [name])
                self.expect("}")
                self.expect(";")
            elif kw == "enum":
                self.parse_enum(scope, line)
            elif kw == "struct":
                if "final" not in annotations:
                    self.error("every struct must be annotated @final (Cyclone and Fast DDS only "
                               "interoperate on final types)", line)
                bad = [a for a in annotations if a not in ("final", "topic", "nested")]
                if bad:
                    self.error(f"annotation @{bad[0]} is not supported", line)
                self.parse_struct(scope, line)
            elif kw == "const":
                self.error("constants are not supported: fastddsgen 2.3 mis-generates module-scoped "
                           "constants used as array bounds; write the number", line)
            else:
                self.error(f"'{kw}' is not supported by avfed's IDL subset", line)

    def parse_const(self, scope, line):
        t = self.type_name()
        if t not in ("long", "unsigned long", "short", "unsigned short", "long long", "unsigned long long"):
            self.error("only integer constants are supported", line)
        name = self.ident()
        self.expect("=")
        num = self.next()
        if num[0] != "number":
            self.error("constant value must be an integer literal", line)
        self.expect(";")
        self.consts["::".join(scope + [name])] = int(num[1], 0)
        self.consts[name] = int(num[1], 0)

    def parse_enum(self, scope, line):
        name = self.ident()
        self.expect("{")
        enumerators = []
        while True:
            enumerators.append(self.ident())
            t = self.next()
            if t[1] == "}":
                break
            if t[1] != ",":
                self.error(f"expected ',' or '}}' in enum {name}", t[2])
        self.expect(";")
        scoped = "::".join(scope + [name])
        self.define(Enum(scoped, enumerators, line, self.path), line)

    def type_name(self):
        words = [self.ident()]
        if words[0] == "unsigned":
            words.append(self.ident())
            if words[1] == "long" and self.peek()[1] == "long":
                words.append(self.ident())
        elif words[0] == "long" and self.peek()[1] == "long":
            words.append(self.ident())
        elif words[0] == "string":
            if self.peek()[1] != "<":
                self.error("unbounded strings are not supported: write string<N>")
            self.next()
            n = self.int_value()
            self.expect(">")
            return ("string", n)
        elif words[0] in ("sequence", "any", "wstring", "map", "union", "typedef"):
            self.error(f"'{words[0]}' is not supported: use fixed arrays with a count field")
        while self.peek()[0] == "scope":
            self.next()
            words[-1] += "::" + self.ident()
        return " ".join(words)

    def int_value(self):
        t = self.next()
        if t[0] == "number":
            return int(t[1], 0)
        if t[0] == "ident" and t[1] in self.consts:
            return self.consts[t[1]]
        self.error(f"expected an integer or a known constant, found '{t[1]}'", t[2])

    def parse_struct(self, scope, line):
        name = self.ident()
        scoped = "::".join(scope + [name])
        self.expect("{")
        members = []
        seen = set()
        while self.peek()[1] != "}":
            mline = self.peek()[2]
            if self.peek()[1] == "@":
                self.error("member annotations (@key, @optional, …) are not supported: topics are keyless")
            t = self.type_name()
            if isinstance(t, str) and t not in PRIMITIVES:
                t = self.resolve(t, scope, mline)
            while True:
                mname = self.ident()
                dims = []
                while self.peek()[1] == "[":
                    self.next()
                    dims.append(self.int_value())
                    self.expect("]")
                if mname.lower() in seen:
                    self.error(f"member '{mname}' declared twice in {scoped}", mline)
                seen.add(mname.lower())
                # fastddsgen is case-insensitive about identifiers: a member named like a type breaks it.
                clash = [k for k in self.types if k.split("::")[-1].lower() == mname.lower()]
                if clash or mname.lower() == name.lower():
                    self.error(f"member '{mname}' of {scoped} has the name of a type "
                               f"(fastddsgen compares identifiers case-insensitively)", mline)
                members.append(Member(t, mname, dims, mline))
                sep = self.next()
                if sep[1] == ";":
                    break
                if sep[1] != ",":
                    self.error(f"expected ',' or ';' after member '{mname}'", sep[2])
        self.expect("}")
        self.expect(";")
        if not members:
            self.error(f"struct {scoped} has no members", line)
        self.define(Struct(scoped, members, line, self.path), line)

    def resolve(self, name, scope, line):
        candidates = [name] if name.startswith("::") is False and "::" in name else []
        for k in range(len(scope), -1, -1):
            candidates.append("::".join(scope[:k] + [name]))
        for c in candidates:
            c = c.lstrip(":")
            if c in self.types:
                return c
        self.error(f"unknown type '{name}'", line)

    def define(self, d, line):
        if d.scoped in self.types:
            self.error(f"type {d.scoped} is defined twice", line)
        for k in self.types:
            if k.lower() == d.scoped.lower():
                self.error(f"type {d.scoped} differs from {k} only in case", line)
        self.types[d.scoped] = d
        self.order.append(d)


# ---------------------------------------------------------------- code generation

def cxx_name(scoped):
    """IDL avfed::Foo -> C++ avfed::msg::Foo; avfed::test::Foo -> avfed::msg::test::Foo."""
    parts = scoped.split("::")
    if parts[0] != "avfed":
        raise IdlError(f"type {scoped} must live in module avfed")
    return "::".join(["avfed", "msg"] + parts[1:])


def c_name(scoped):
    return scoped.replace("::", "_")


def ns_of(scoped):
    return "::".join(["avfed", "msg"] + scoped.split("::")[1:-1])


def canonical(p, t, seen=None):
    """A canonical text of a type and everything it contains: its hash is the type hash."""
    if seen is None:
        seen = set()
    if isinstance(t, tuple):
        return f"string<{t[1]}>"
    if t in PRIMITIVES:
        return t
    d = p.types[t]
    if t in seen:
        return t
    seen.add(t)
    if isinstance(d, Enum):
        return f"enum {t}{{{','.join(d.enumerators)}}}"
    body = ";".join(canonical(p, m.type, seen) + " " + m.name + "".join(f"[{n}]" for n in m.dims)
                    for m in d.members)
    return f"struct {t}{{{body}}}"


def idl_text(p, t, out=None, done=None):
    """The OMG IDL text of a type and its dependencies, dependencies first (MCAP 'omgidl' schema)."""
    if out is None:
        out, done = [], set()
    if isinstance(t, tuple) or t in PRIMITIVES or t in done:
        return out
    d = p.types[t]
    if isinstance(d, Struct):
        for m in d.members:
            idl_text(p, m.type, out, done)
    done.add(t)
    parts = t.split("::")
    opening = " ".join(f"module {x} {{" for x in parts[:-1])
    closing = " ".join("};" for _ in parts[:-1])
    if isinstance(d, Enum):
        out.append(f"{opening} enum {parts[-1]} {{ {', '.join(d.enumerators)} }}; {closing}")
    else:
        def tname(mt):
            return f"string<{mt[1]}>" if isinstance(mt, tuple) else mt
        members = " ".join(f"{tname(m.type)} {m.name}{''.join(f'[{n}]' for n in m.dims)};" for m in d.members)
        out.append(f"{opening} @final struct {parts[-1]} {{ {members} }}; {closing}")
    return out


def max_cdr(p, t, offset):
    """Largest XCDR1 size: returns the end offset after the member starting at `offset`."""
    if isinstance(t, tuple):
        offset = (offset + 3) & ~3
        return offset + 4 + t[1] + 1
    if t in PRIMITIVES:
        size = PRIMITIVES[t][1]
        return ((offset + size - 1) & ~(size - 1)) + size
    d = p.types[t]
    if isinstance(d, Enum):
        return ((offset + 3) & ~3) + 4
    for m in d.members:
        count = 1
        for n in m.dims:
            count *= n
        for _ in range(count):
            offset = max_cdr(p, m.type, offset)
    return offset


def member_cxx_type(m):
    t = m.type
    if isinstance(t, tuple):
        return f"::avfed::BoundedString<{t[1]}>"
    if t in PRIMITIVES:
        return PRIMITIVES[t][0]
    return "::" + cxx_name(t)


def loops(m, var_prefix, body_fn, indent):
    """Emit nested loops over the array dimensions of member m."""
    lines = []
    idx = ""
    pad = indent
    for k, n in enumerate(m.dims):
        lines.append(f"{pad}for (std::size_t i{k} = 0; i{k} < {n}; ++i{k}) {{")
        idx += f"[i{k}]"
        pad += "  "
    lines.append(pad + body_fn(f"{var_prefix}.{m.name}{idx}"))
    for _ in m.dims:
        pad = pad[:-2]
        lines.append(pad + "}")
    return lines


def generate(p, path, plain_dir, cyc_dir):
    rel = os.path.relpath(path, p.root)
    rel_dir = os.path.dirname(rel)
    base = os.path.splitext(os.path.basename(rel))[0]
    defs = [d for d in p.order if d.path == path]
    guard_inc = [os.path.splitext(p.relative(i))[0] for i in p.includes[path]]

    h = ["// Generated by tools/idlgen.py from " + rel + ". Do not edit; the IDL is the only field list.",
         "#pragma once", "#include <cstddef>", "#include <cstdint>", '#include "avfed/codec.hpp"']
    h += [f'#include "{g}.hpp"' for g in guard_inc]
    cpp = ["// Generated by tools/idlgen.py from " + rel + ". Do not edit.",
           f'#include "{os.path.join(rel_dir, base)}.hpp"', ""]

    for d in defs:
        ns = ns_of(d.scoped)
        short = d.scoped.split("::")[-1]
        full = cxx_name(d.scoped)
        h.append(f"\nnamespace {ns} {{")
        if isinstance(d, Enum):
            h.append(f"enum class {short} : std::int32_t {{")
            for k, e in enumerate(d.enumerators):
                h.append(f"  {e} = {k},")
            h.append("};")
            h.append(f"inline constexpr std::int32_t {short}_count = {len(d.enumerators)};")
            h.append(f"inline const char* ToString({short} v) {{")
            h.append("  switch (v) {")
            for e in d.enumerators:
                h.append(f"    case {short}::{e}: return \"{e}\";")
            h.append("  }")
            h.append("  return \"?\";")
            h.append("}")
            h.append(f"}}  // namespace {ns}")
            continue
        h.append(f"struct {short} {{")
        for m in d.members:
            dims = "".join(f"[{n}]" for n in m.dims)
            h.append(f"  {member_cxx_type(m)} {m.name}{dims}{{}};")
        h.append(f"  friend bool operator==(const {short}&, const {short}&) = default;")
        h.append("};")
        # visitor: v(name, field) for every leaf or nested struct member
        for cv in ("", "const "):
            h.append(f"template <class V> void VisitFields(V& v, {cv}{short}& x) {{")
            for m in d.members:
                h.append(f"  v(\"{m.name}\", x.{m.name});")
            h.append("}")
        h.append(f"void Serialize(::avfed::CdrWriter& w, const {short}& x);")
        h.append(f"void Deserialize(::avfed::CdrReader& r, {short}& x);")
        h.append(f"}}  // namespace {ns}")
        h.append("template <>")
        h.append(f"struct avfed::TypeTraits<{full}> {{")
        h.append(f"  static constexpr const char* kName = \"{d.scoped}\";")
        h.append(f"  static constexpr std::uint64_t kHash = 0x{fnv1a64(canonical(p, d.scoped)):016x}ull;")
        h.append(f"  static constexpr std::size_t kMaxCdrSize = {max_cdr(p, d.scoped, 0) + 4};")
        idl = " ".join(idl_text(p, d.scoped)).replace("\\", "\\\\").replace('"', '\\"')
        h.append(f"  static constexpr const char* kIdl = \"{idl}\";")
        h.append("  static const void* CycloneDescriptor();  // defined in the _cyclone library")
        h.append("};")

        # codec bodies
        cpp.append(f"void {ns}::Serialize(::avfed::CdrWriter& w, const {short}& x) {{")
        for m in d.members:
            cpp += loops(m, "x", lambda e, m=m: write_expr(p, m, e), "  ")
        cpp.append("}")
        cpp.append(f"void {ns}::Deserialize(::avfed::CdrReader& r, {short}& x) {{")
        for m in d.members:
            cpp += loops(m, "x", lambda e, m=m: read_expr(p, m, e), "  ")
        cpp.append("}")

    # Registration of the sample types (structs whose first member is the Stamp header).
    samples = [d for d in defs if isinstance(d, Struct) and d.members[0].name == "header"
               and d.members[0].type == "avfed::Stamp" and not d.members[0].dims]
    h.insert(4, "#include <vector>")

    os.makedirs(os.path.join(plain_dir, rel_dir), exist_ok=True)
    write_if_changed(os.path.join(plain_dir, rel_dir, base + ".hpp"), "\n".join(h) + "\n")
    write_if_changed(os.path.join(plain_dir, rel_dir, base + "_types.cpp"), "\n".join(cpp) + "\n")

    # Cyclone adapter: proves layout identity at compile time.
    c = ["// Generated by tools/idlgen.py from " + rel + ". Do not edit.",
         "#include <cstddef>", "#include <type_traits>",
         f'#include "{os.path.join(rel_dir, base)}.hpp"',
         f'#include "{os.path.join(rel_dir, base)}.h"', ""]
    for d in defs:
        if isinstance(d, Enum):
            c.append(f"static_assert(sizeof({c_name(d.scoped)}) == sizeof({cxx_name(d.scoped)}));")
            continue
        full, cn = cxx_name(d.scoped), c_name(d.scoped)
        c.append(f"static_assert(std::is_standard_layout_v<{full}> && std::is_trivially_copyable_v<{full}>);")
        c.append(f"static_assert(sizeof({full}) == sizeof({cn}), \"{d.scoped}: layout differs from idlc\");")
        c.append(f"static_assert(alignof({full}) == alignof({cn}), \"{d.scoped}: alignment differs from idlc\");")
        for m in d.members:
            c.append(f"static_assert(offsetof({full}, {m.name}) == offsetof({cn}, {m.name}), "
                     f"\"{d.scoped}.{m.name}: offset differs from idlc\");")
            c.append(f"static_assert(sizeof({full}::{m.name}) == sizeof({cn}::{m.name}), "
                     f"\"{d.scoped}.{m.name}: size differs from idlc\");")
        c.append(f"const void* avfed::TypeTraits<{full}>::CycloneDescriptor() {{ return &{cn}_desc; }}")
    # The sample types register themselves when this library is loaded (an executable that links
    # it, or a federate plugin): the recorder, replayer and tools find every type of the process
    # by name, with no list fixed at configure time.
    c.append('#include "avfed/type_ops.hpp"')
    if samples:
        c.append("namespace {")
        c.append("const ::avfed::TypeRegistrar kRegistered{")
        for d in samples:
            c.append(f"    &::avfed::OpsOf<{cxx_name(d.scoped)}>(),")
        c.append("};")
        c.append("}  // namespace")
    os.makedirs(os.path.join(cyc_dir, rel_dir), exist_ok=True)
    write_if_changed(os.path.join(cyc_dir, rel_dir, base + "_cyclone.cpp"), "\n".join(c) + "\n")


def write_expr(p, m, e):
    t = m.type
    if isinstance(t, tuple):
        return f"w.String({e}.data, {t[1]});"
    if t in PRIMITIVES:
        return f"w.Put({e});"
    if isinstance(p.types[t], Enum):
        return f"w.Put(static_cast<std::int32_t>({e}));"
    return f"Serialize(w, {e});"


def read_expr(p, m, e):
    t = m.type
    if isinstance(t, tuple):
        return f"r.String({e}.data, {t[1]}, \"{m.name}\");"
    if t in PRIMITIVES:
        return f"r.Get({e}, \"{m.name}\");"
    d = p.types[t]
    if isinstance(d, Enum):
        return f"r.Enum({e}, {len(d.enumerators)}, \"{m.name}\");"
    return f"Deserialize(r, {e});"


def write_if_changed(path, text):
    try:
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return
    except FileNotFoundError:
        pass
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", required=True, help="IDL include root")
    ap.add_argument("--plain", required=True)
    ap.add_argument("--cyclone", required=True)
    ap.add_argument("-I", dest="include_dirs", action="append", default=[],
                    help="further IDL include root (searched after --root)")
    ap.add_argument("idl", nargs="+")
    a = ap.parse_args()
    try:
        for f in a.idl:
            p = Parser(os.path.abspath(a.root), a.include_dirs)
            p.parse_file(f)
            generate(p, os.path.abspath(f), a.plain, a.cyclone)
    except IdlError as e:
        print(f"idlgen: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
