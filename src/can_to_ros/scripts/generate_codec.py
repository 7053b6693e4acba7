#!/usr/bin/env python3
"""Generate the C++ CAN codec of one DBC (run by CMake at build time).

For every message: a struct of physical values with static decode() (length and Toyota
checksum checked first) and encode() (checksum computed), a typed id -> decoder dispatch
(`dispatch(id, extended, data, len, visitor)`), and a generic by-name table (MessageInfo) for
the tools and the differential test. Bit positions follow the DBC exactly: Intel (@1) start
bits are the LSB, Motorola (@0) start bits are the MSB in the DBC's sawtooth numbering.

With --topics, the topic map (which messages feed / trigger which ROS topic) is read from that
YAML and emitted too; every message it names must exist in the DBC.

Usage: generate_codec.py --dbc FILE --namespace NS --out-header H --out-source CPP
                         [--topics topics.yaml] [--non-strict]
"""
import argparse
import fnmatch
import os
import re
import sys

import cantools

CPP_KEYWORDS = set("""alignas alignof and and_eq asm auto bitand bitor bool break case catch char
char8_t char16_t char32_t class compl concept const consteval constexpr constinit const_cast
continue co_await co_return co_yield decltype default delete do double dynamic_cast else enum
explicit export extern false float for friend goto if inline int long mutable namespace new
noexcept not not_eq nullptr operator or or_eq private protected public register
reinterpret_cast requires return short signed sizeof static static_assert static_cast struct
switch template this thread_local throw true try typedef typeid typename union unsigned using
virtual void volatile wchar_t while xor xor_eq decode encode signals""".split())


def camel(name):
    parts = [p for p in re.split(r"[^A-Za-z0-9]+", name) if p]
    s = "".join(p[:1].upper() + p[1:].lower() for p in parts) or "Msg"
    return s if not s[0].isdigit() else "M" + s


def member(name):
    s = re.sub(r"[^A-Za-z0-9_]", "_", name).lower()
    if not s or s[0].isdigit() or s[0] == "_":
        s = "s_" + s.lstrip("_")
    if s in CPP_KEYWORDS:
        s += "_"
    return s


def is_int(x):
    return float(x) == int(x)


def cstr(s):
    return '"' + (s or "").replace("\\", "\\\\").replace('"', '\\"') + '"'


def num(x):
    """A C++ double literal that round-trips."""
    r = repr(float(x))
    if r in ("inf", "-inf", "nan"):
        return {"inf": "HUGE_VAL", "-inf": "-HUGE_VAL", "nan": "NAN"}[r]
    return r


class Sig:
    def __init__(self, s, index):
        self.s = s
        self.index = index
        self.name = s.name
        self.start = s.start
        self.length = s.length
        self.motorola = s.byte_order == "big_endian"
        self.signed = bool(s.is_signed)
        self.is_float = bool(s.is_float)
        self.scale = float(s.scale)
        self.offset = float(s.offset)
        self.integer = (not self.is_float) and is_int(self.scale) and is_int(self.offset)
        self.mask = (1 << self.length) - 1
        self.mux_ids = s.multiplexer_ids or []
        self.mux_signal = s.multiplexer_signal
        self.is_multiplexer = bool(s.is_multiplexer)
        self.unit = s.unit or ""
        self.minimum = s.minimum
        self.maximum = s.maximum
        if self.is_float:
            self.ctype = "float" if self.length == 32 else "double"
        elif self.integer:
            unsigned = (not self.signed) and self.scale >= 0 and self.offset >= 0
            if self.length == 1 and unsigned and self.scale == 1 and self.offset == 0:
                self.ctype = "bool"
            else:
                self.ctype = "uint64_t" if unsigned else "int64_t"
        else:
            self.ctype = "double"

    def motorola_shift(self):
        pos = (self.start // 8) * 8 + (7 - self.start % 8)
        shift = 64 - (pos + self.length)
        if shift < 0:
            raise SystemExit(f"signal {self.name}: Motorola start {self.start} length {self.length} "
                             "runs past the end of the frame")
        return shift

    def extract(self, wide):
        """C++ expression of the raw bits (uint64_t)."""
        mask = f"UINT64_C(0x{self.mask:X})"
        if wide:
            return f"codec::getBits(data, {self.start}, {self.length}, {str(self.motorola).lower()})"
        if self.motorola:
            sh = self.motorola_shift()
            return f"((be >> {sh}) & {mask})" if sh else f"(be & {mask})"
        if self.start + self.length > 64:
            raise SystemExit(f"signal {self.name}: Intel start {self.start} length {self.length} past 64 bits")
        return f"((le >> {self.start}) & {mask})" if self.start else f"(le & {mask})"

    def raw_to_member(self, raw):
        """C++ expression of the physical value of the struct member from raw bits."""
        if self.is_float:
            return f"codec::bitsToFloat({raw})" if self.length == 32 else f"codec::bitsToDouble({raw})"
        val = f"codec::signExtend({raw}, {self.length})" if self.signed else raw
        if self.ctype == "bool":
            return f"({raw} != 0)"
        if self.integer:
            sc, off = int(self.scale), int(self.offset)
            t = self.ctype
            e = f"static_cast<{t}>({val})"
            if sc != 1:
                e = f"{e} * {t}({sc})" if sc > 0 else f"{e} * int64_t({sc})"
            if off:
                e = f"{e} + {t}({off})" if off > 0 else f"{e} - {t}({-off})"
            return e
        e = f"static_cast<double>({val})"
        if self.scale != 1:
            e = f"{e} * {num(self.scale)}"
        if self.offset:
            e = f"{e} + {num(self.offset)}"
        return e

    def member_to_raw(self, value, raw_var):
        """C++ statement(s) setting raw_var (uint64_t) from the member; clears ok on saturation."""
        if self.is_float:
            f = "floatToBits" if self.length == 32 else "doubleToBits"
            return f"{raw_var} = codec::{f}({value});"
        if self.ctype == "bool":
            return f"{raw_var} = {value} ? 1u : 0u;"
        if self.integer:
            if self.ctype == "uint64_t" and self.scale == 1 and self.offset == 0:
                if self.length == 64:
                    return f"{raw_var} = {value};"
                return (f"{raw_var} = {value}; if ({raw_var} > UINT64_C(0x{self.mask:X})) "
                        f"{{ {raw_var} = UINT64_C(0x{self.mask:X}); ok = false; }}")
            return (f"ok &= codec::intToRaw(static_cast<int64_t>({value}), {int(self.scale)}, {int(self.offset)}, "
                    f"{self.length}, {str(self.signed).lower()}, &{raw_var});")
        fn = "physToRawSigned" if self.signed else "physToRawUnsigned"
        return f"ok &= codec::{fn}({value}, {num(self.scale)}, {num(self.offset)}, {self.length}, &{raw_var});"

    def insert(self, raw, wide):
        if wide:
            return f"codec::setBits(data, {self.start}, {self.length}, {str(self.motorola).lower()}, {raw});"
        if self.motorola:
            sh = self.motorola_shift()
            return f"be |= {raw} << {sh};" if sh else f"be |= {raw};"
        return f"le |= {raw} << {self.start};" if self.start else f"le |= {raw};"


class Msg:
    def __init__(self, m):
        self.m = m
        self.name = m.name
        self.id = m.frame_id
        self.extended = bool(m.is_extended_frame)
        self.length = m.length
        self.wide = self.length > 8
        self.sigs = [Sig(s, i) for i, s in enumerate(m.signals)]
        used = set()
        for s in self.sigs:
            n = member(s.name)
            while n in used:
                n += "_"
            used.add(n)
            s.member = n
        by_name = {s.name: s for s in self.sigs}
        for s in self.sigs:
            s.mux_parent = by_name[s.mux_signal] if s.mux_signal else None
        cs = by_name.get("CHECKSUM")
        last_byte_start = (self.length - 1) * 8 + (7 if (cs and cs.motorola) else 0)
        self.checksum = bool(cs and cs.length == 8 and cs.start == last_byte_start and not cs.signed
                             and cs.scale == 1 and cs.offset == 0)

    def presence(self, s, raw_of):
        """C++ condition under which signal s is in the frame (nested multiplexing included)."""
        conds = []
        while s.mux_parent is not None:
            p = s.mux_parent
            ids = " || ".join(f"{raw_of(p)} == {i}u" for i in s.mux_ids)
            conds.append(f"({ids})")
            s = p
        return " && ".join(conds) if conds else "true"


def gen_struct(msg):
    L = []
    L.append(f"// {msg.name} (0x{msg.id:X}{', extended' if msg.extended else ''}), {msg.length} bytes"
             f"{', Toyota checksum' if msg.checksum else ''}")
    L.append(f"struct {msg.cname} {{")
    L.append(f"  static constexpr uint32_t kId = 0x{msg.id:X};")
    L.append(f"  static constexpr bool kExtended = {str(msg.extended).lower()};")
    L.append(f"  static constexpr uint8_t kLength = {msg.length};")
    L.append(f"  static constexpr bool kHasChecksum = {str(msg.checksum).lower()};")
    L.append(f"  static constexpr const char* kName = {cstr(msg.name)};")
    L.append("")
    for s in msg.sigs:
        mux = ""
        if s.is_multiplexer:
            mux = ", multiplexer"
        if s.mux_parent is not None:
            mux = f", present when {s.mux_parent.name} in {{{', '.join(map(str, s.mux_ids))}}}"
        L.append(f"  {s.ctype} {s.member} = {{}};  // {s.name} [{s.unit}] "
                 f"{s.start}|{s.length}@{0 if s.motorola else 1}{'-' if s.signed else '+'} "
                 f"({s.scale:g},{s.offset:g}){mux}")
    L.append("")
    L.append("  // Checks the length (and the checksum), then fills every signal the frame carries.")
    L.append(f"  static DecodeStatus decode(const uint8_t* data, uint8_t len, {msg.cname}* out) {{")
    L.append("    if (len != kLength) return DecodeStatus::kBadLength;")
    if msg.checksum:
        L.append("    if (data[kLength - 1] != codec::toyotaChecksum(kId, data, kLength)) return DecodeStatus::kBadChecksum;")
    if not msg.wide and msg.sigs:
        if any(s.motorola for s in msg.sigs):
            L.append("    const uint64_t be = codec::loadBe64(data, kLength);")
        if any(not s.motorola for s in msg.sigs):
            L.append("    const uint64_t le = codec::loadLe64(data, kLength);")
    muxes = [s for s in msg.sigs if s.is_multiplexer]
    for p in muxes:
        L.append(f"    const uint64_t mux_{p.index} = {p.extract(msg.wide)};")

    def raw_of(p):
        return f"mux_{p.index}"
    for s in msg.sigs:
        expr = f"out->{s.member} = {s.raw_to_member(s.extract(msg.wide) if not s.is_multiplexer else f'mux_{s.index}')};"
        cond = msg.presence(s, raw_of)
        if cond == "true":
            L.append(f"    {expr}")
        else:
            L.append(f"    if ({cond}) {expr} else out->{s.member} = {{}};")
    if not msg.sigs:
        L.append("    (void)data; (void)out;")
    L.append("    return DecodeStatus::kOk;")
    L.append("  }")
    L.append("")
    L.append("  // Writes kLength bytes (unused bits 0) and computes the checksum. Returns false when a")
    L.append("  // value had to be saturated to fit its field (it is then sent saturated).")
    L.append("  bool encode(uint8_t* data) const {")
    L.append("    bool ok = true;")
    if msg.wide:
        L.append("    std::memset(data, 0, kLength);")
    else:
        L.append("    uint64_t be = 0, le = 0;")
    for p in muxes:
        L.append(f"    uint64_t mux_{p.index} = 0;")
        L.append(f"    {p.member_to_raw(p.member, f'mux_{p.index}')}")
    for s in msg.sigs:
        if s.name == "CHECKSUM" and msg.checksum:
            continue
        cond = msg.presence(s, raw_of)
        if s.is_multiplexer:
            body = s.insert(f"mux_{s.index}", msg.wide)
        else:
            body = f"uint64_t r = 0; {s.member_to_raw(s.member, 'r')} {s.insert('r', msg.wide)}"
        L.append(f"    {{ {body} }}" if cond == "true" else f"    if ({cond}) {{ {body} }}")
    if not msg.wide:
        L.append("    codec::storeBe64(be, data, kLength);")
        L.append("    uint8_t l[8];")
        L.append("    codec::storeLe64(le, l, 8);")
        L.append("    for (uint8_t i = 0; i < kLength; ++i) data[i] |= l[i];")
    if msg.checksum:
        L.append("    data[kLength - 1] = codec::toyotaChecksum(kId, data, kLength);")
    L.append("    return ok;")
    L.append("  }")
    L.append("};")
    return "\n".join(L)


def resolve(patterns, msgs, what):
    out = []
    for p in patterns:
        hit = [m for m in msgs if fnmatch.fnmatchcase(m.name, p)]
        if not hit:
            raise SystemExit(f"topics: {what} names '{p}', which matches no message of the DBC")
        out.extend(h for h in hit if h not in out)
    return out


def gen_topics(path, msgs):
    import yaml
    with open(path) as f:
        doc = yaml.safe_load(f)
    topics = doc.get("topics") or []
    if not topics or len(topics) > 32:
        raise SystemExit(f"{path}: needs a 'topics' list of 1..32 entries")
    L = ["", "// Topic map from " + os.path.basename(path) + " (data, not code).", "namespace topics {"]
    L.append(f"constexpr int kCount = {len(topics)};")
    for i, t in enumerate(topics):
        key = t["key"]
        L.append(f"constexpr uint32_t k{camel(key)} = 1u << {i};  // {t['name']}")
    L.append("constexpr const char* kNames[kCount] = {" + ", ".join(cstr(t["name"]) for t in topics) + "};")
    L.append("constexpr const char* kKeys[kCount] = {" + ", ".join(cstr(t["key"]) for t in topics) + "};")
    feeds, triggers = {}, {}
    for i, t in enumerate(topics):
        for m in resolve(t.get("feeds", []), msgs, t["name"] + " feeds"):
            feeds[m] = feeds.get(m, 0) | (1 << i)
        for m in resolve(t.get("publish_on", []), msgs, t["name"] + " publish_on"):
            triggers[m] = triggers.get(m, 0) | (1 << i)
    for fname, table, what in (("feeds", feeds, "feeds"), ("publishedOn", triggers, "publishes")):
        L.append(f"// Topics whose content the message {what}.")
        L.append(f"inline uint32_t {fname}(uint32_t id, bool extended = false) {{")
        L.append("  if (extended) return 0;" if not any(m.extended for m in table) else "")
        L.append("  switch (id) {")
        for m, bits in sorted(table.items(), key=lambda kv: kv[0].id):
            if not m.extended:
                L.append(f"    case 0x{m.id:X}: return 0x{bits:X}u;  // {m.name}")
        L.append("    default: return 0;")
        L.append("  }")
        L.append("}")
    L.append("}  // namespace topics")
    return "\n".join(L)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--namespace", required=True, help="C++ namespace inside can_to_ros")
    ap.add_argument("--out-header", required=True)
    ap.add_argument("--out-source", required=True)
    ap.add_argument("--include", required=True, help="include path of the header, e.g. can_to_ros/dbc/x.h")
    ap.add_argument("--topics")
    ap.add_argument("--non-strict", action="store_true", help="cantools strict=False (overlapping signals)")
    a = ap.parse_args()

    db = cantools.database.load_file(a.dbc, strict=not a.non_strict)
    msgs = [Msg(m) for m in sorted(db.messages, key=lambda m: (m.is_extended_frame, m.frame_id))]
    seen = {}
    for m in msgs:
        c = camel(m.name)
        if c in seen:
            c = f"{c}{m.id:X}"
        seen[c] = m
        m.cname = c
    ns = a.namespace
    base = os.path.basename(a.dbc)

    H = ["// Generated by can_to_ros/scripts/generate_codec.py from " + base + ". Do not edit:",
         "// the build regenerates it whenever the DBC or the generator changes.",
         "#pragma once", "", "#include <cstdint>", "#include <cstring>", "",
         '#include "can_to_ros/core/codec_runtime.h"', "",
         f"namespace can_to_ros {{\nnamespace {ns} {{", "",
         "using codec::DecodeStatus;", f"constexpr const char* kDbcFile = {cstr(base)};",
         f"constexpr int kMessageCount = {len(msgs)};", ""]
    for m in msgs:
        H.append(gen_struct(m))
        H.append("")
    # typed dispatch
    H.append("// Decodes a frame by id into its struct and calls visit(const Struct&) when it is")
    H.append("// valid. A frame of the wrong length or with a bad checksum is never visited.")
    H.append("template <class Visitor>")
    H.append("DecodeStatus dispatch(uint32_t id, bool extended, const uint8_t* data, uint8_t len, Visitor&& visit) {")
    for ext in (False, True):
        group = [m for m in msgs if m.extended == ext]
        if not group:
            continue
        H.append(f"  if ({'' if ext else '!'}extended) {{")
        H.append("    switch (id) {")
        for m in group:
            H.append(f"      case 0x{m.id:X}: {{ {m.cname} m; const DecodeStatus s = {m.cname}::decode(data, len, &m); "
                     "if (s == DecodeStatus::kOk) visit(static_cast<const decltype(m)&>(m)); return s; }")
        H.append("      default: break;")
        H.append("    }")
        H.append("  }")
    H.append("  (void)data; (void)len; (void)visit;")
    H.append("  return DecodeStatus::kUnknownId;")
    H.append("}")
    H.append("")
    H.append("// The generic (by name) view: every message, sorted by (extended, id).")
    H.append("const codec::MessageInfo* messages();")
    H.append("const codec::MessageInfo* findMessage(uint32_t id, bool extended = false);")
    H.append("const codec::MessageInfo* findMessageByName(const char* name);")
    if a.topics:
        H.append(gen_topics(a.topics, msgs))
    H.append("")
    H.append(f"}}  // namespace {ns}\n}}  // namespace can_to_ros")

    C = ["// Generated by can_to_ros/scripts/generate_codec.py from " + base + ". Do not edit.",
         f'#include "{a.include}"', "", "#include <cmath>", "#include <cstring>", "",
         f"namespace can_to_ros {{\nnamespace {ns} {{", "namespace {", ""]
    for m in msgs:
        C.append(f"const codec::SignalInfo k{m.cname}Signals[] = {{")
        for s in m.sigs:
            mi = s.mux_parent.index if s.mux_parent is not None else -1
            mn = num(s.minimum) if s.minimum is not None else "-HUGE_VAL"
            mx = num(s.maximum) if s.maximum is not None else "HUGE_VAL"
            C.append(f"  {{{cstr(s.name)}, {cstr(s.unit)}, {s.start}, {s.length}, {str(s.motorola).lower()}, "
                     f"{str(s.signed).lower()}, {str(s.is_float).lower()}, {str(s.integer).lower()}, "
                     f"{num(s.scale)}, {num(s.offset)}, {mn}, {mx}, {mi}, {str(s.is_multiplexer).lower()}}},")
        if not m.sigs:
            C.append("  {\"\", \"\", 0, 0, false, false, false, false, 1, 0, 0, 0, -1, false},")
        C.append("};")
        # generic decode through the typed one
        C.append(f"DecodeStatus decode{m.cname}(const uint8_t* data, uint8_t len, codec::SignalValue* v) {{")
        C.append(f"  {m.cname} m;")
        C.append(f"  const DecodeStatus st = {m.cname}::decode(data, len, &m);")
        C.append("  if (st != DecodeStatus::kOk) return st;")
        for s in m.sigs:
            cond = m.presence(s, lambda p: f"static_cast<uint64_t>(m.{p.member})")
            if s.ctype in ("double", "float"):
                set_ = f"v[{s.index}].value = m.{s.member}; v[{s.index}].ivalue = 0;"
            elif s.ctype == "uint64_t":
                set_ = (f"v[{s.index}].value = static_cast<double>(m.{s.member}); "
                        f"v[{s.index}].ivalue = static_cast<int64_t>(m.{s.member});")
            else:
                set_ = (f"v[{s.index}].value = static_cast<double>(m.{s.member}); "
                        f"v[{s.index}].ivalue = static_cast<int64_t>(m.{s.member});")
            C.append(f"  v[{s.index}].present = {cond}; {set_}")
        C.append("  return DecodeStatus::kOk;")
        C.append("}")
        C.append(f"bool encode{m.cname}(const codec::SignalValue* v, uint8_t* data) {{")
        C.append(f"  {m.cname} m;")
        for s in m.sigs:
            if s.ctype in ("double", "float"):
                C.append(f"  m.{s.member} = static_cast<{s.ctype}>(v[{s.index}].value);")
            elif s.ctype == "bool":
                C.append(f"  m.{s.member} = v[{s.index}].ivalue != 0;")
            else:
                C.append(f"  m.{s.member} = static_cast<{s.ctype}>(v[{s.index}].ivalue);")
        if not m.sigs:
            C.append("  (void)v;")
        C.append("  return m.encode(data);")
        C.append("}")
        C.append("")
    C.append("const codec::MessageInfo kMessages[] = {")
    for m in msgs:
        C.append(f"  {{0x{m.id:X}, {str(m.extended).lower()}, {cstr(m.name)}, {m.length}, "
                 f"{str(m.checksum).lower()}, k{m.cname}Signals, {len(m.sigs)}, decode{m.cname}, encode{m.cname}}},")
    C.append("};")
    C.append("}  // namespace")
    C.append("")
    C.append("const codec::MessageInfo* messages() { return kMessages; }")
    C.append("")
    C.append("const codec::MessageInfo* findMessage(uint32_t id, bool extended) {")
    C.append("  // kMessages is sorted by (extended, id): binary search.")
    C.append("  int lo = 0, hi = kMessageCount - 1;")
    C.append("  while (lo <= hi) {")
    C.append("    const int mid = (lo + hi) / 2;")
    C.append("    const codec::MessageInfo& m = kMessages[mid];")
    C.append("    if (m.is_extended == extended && m.id == id) return &m;")
    C.append("    if (m.is_extended < extended || (m.is_extended == extended && m.id < id)) lo = mid + 1;")
    C.append("    else hi = mid - 1;")
    C.append("  }")
    C.append("  return nullptr;")
    C.append("}")
    C.append("")
    C.append("const codec::MessageInfo* findMessageByName(const char* name) {")
    C.append("  for (const codec::MessageInfo& m : kMessages)")
    C.append("    if (std::strcmp(m.name, name) == 0) return &m;")
    C.append("  return nullptr;")
    C.append("}")
    C.append("")
    C.append(f"}}  // namespace {ns}\n}}  // namespace can_to_ros")

    for path, lines in ((a.out_header, H), (a.out_source, C)):
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        text = "\n".join(lines) + "\n"
        with open(path, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
