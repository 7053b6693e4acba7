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
from string import Template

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


def fnv1a64(path):
    h = 0xCBF29CE484222325
    with open(path, "rb") as f:
        for b in f.read():
            h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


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


# ---------------------------------------------------------------------------------------------
# The generated files' shape. Each template is the C++ as it comes out; the $placeholders are
# filled below with per-message and per-signal lines (each line ends with its newline, so an empty
# list leaves no blank line behind).

HEADER = Template("""\
// Generated by can_to_ros/scripts/generate_codec.py from $dbc_file. Do not edit:
// the build regenerates it whenever the DBC or the generator changes.
#pragma once

#include <cstdint>
#include <cstring>

#include "can_to_ros/core/codec_runtime.h"

namespace can_to_ros {
namespace $ns {

using codec::DecodeStatus;
constexpr const char* kDbcFile = $dbc_file_literal;
// FNV-1a (64-bit) of the DBC file's bytes: tells a file of the same name from this one.
constexpr uint64_t kDbcFileFnv1a64 = UINT64_C(0x$dbc_fnv1a64);
constexpr int kMessageCount = $message_count;

${structs}// Decodes a frame by id into its struct and calls visit(const Struct&) when it is
// valid. A frame of the wrong length or with a bad checksum is never visited.
template <class Visitor>
DecodeStatus dispatch(uint32_t id, bool extended, const uint8_t* data, uint8_t len, Visitor&& visit) {
${dispatch_groups}  (void)data; (void)len; (void)visit;
  return DecodeStatus::kUnknownId;
}

// The generic (by name) view: every message, sorted by (extended, id).
const codec::MessageInfo* messages();
const codec::MessageInfo* findMessage(uint32_t id, bool extended = false);
const codec::MessageInfo* findMessageByName(const char* name);
${topics}
}  // namespace $ns
}  // namespace can_to_ros
""")

# One message: its struct of physical values with the typed decode() and encode().
STRUCT = Template("""\
// $name (0x$id_hex$extended_note), $length bytes$checksum_note
struct $cname {
  static constexpr uint32_t kId = 0x$id_hex;
  static constexpr bool kExtended = $extended;
  static constexpr uint8_t kLength = $length;
  static constexpr bool kHasChecksum = $has_checksum;
  static constexpr const char* kName = $name_literal;

${members}
  // Checks the length (and the checksum), then fills every signal the frame carries.
  static DecodeStatus decode(const uint8_t* data, uint8_t len, $cname* out) {
    if (len != kLength) return DecodeStatus::kBadLength;
${decode_body}    return DecodeStatus::kOk;
  }

  // Writes kLength bytes (unused bits 0) and computes the checksum. Returns false when a
  // value had to be saturated to fit its field (it is then sent saturated).
  bool encode(uint8_t* data) const {
    bool ok = true;
${encode_body}    return ok;
  }
};
""")

# The standard or the extended ids of dispatch().
DISPATCH_GROUP = Template("""\
  if (${not_}extended) {
    switch (id) {
${cases}      default: break;
    }
  }
""")
DISPATCH_CASE = Template(
    "      case 0x$id_hex: { $cname m; const DecodeStatus s = $cname::decode(data, len, &m); "
    "if (s == DecodeStatus::kOk) visit(static_cast<const decltype(m)&>(m)); return s; }\n")

SOURCE = Template("""\
// Generated by can_to_ros/scripts/generate_codec.py from $dbc_file. Do not edit.
#include "$include"

#include <cmath>
#include <cstring>

namespace can_to_ros {
namespace $ns {
namespace {

${tables}const codec::MessageInfo kMessages[] = {
${message_rows}};
}  // namespace

const codec::MessageInfo* messages() { return kMessages; }

const codec::MessageInfo* findMessage(uint32_t id, bool extended) {
  // kMessages is sorted by (extended, id): binary search.
  int lo = 0, hi = kMessageCount - 1;
  while (lo <= hi) {
    const int mid = (lo + hi) / 2;
    const codec::MessageInfo& m = kMessages[mid];
    if (m.is_extended == extended && m.id == id) return &m;
    if (m.is_extended < extended || (m.is_extended == extended && m.id < id)) lo = mid + 1;
    else hi = mid - 1;
  }
  return nullptr;
}

const codec::MessageInfo* findMessageByName(const char* name) {
  for (const codec::MessageInfo& m : kMessages)
    if (std::strcmp(m.name, name) == 0) return &m;
  return nullptr;
}

}  // namespace $ns
}  // namespace can_to_ros
""")

# One message's generic (by name) table and its decode / encode through the typed struct.
TABLE = Template("""\
const codec::SignalInfo k${cname}Signals[] = {
${signal_rows}};
DecodeStatus decode$cname(const uint8_t* data, uint8_t len, codec::SignalValue* v) {
  $cname m;
  const DecodeStatus st = $cname::decode(data, len, &m);
  if (st != DecodeStatus::kOk) return st;
${generic_decode}  return DecodeStatus::kOk;
}
bool encode$cname(const codec::SignalValue* v, uint8_t* data) {
  $cname m;
${generic_encode}  return m.encode(data);
}

""")
MESSAGE_ROW = Template(
    "  {0x$id_hex, $extended, $name_literal, $length, $has_checksum, k${cname}Signals, $n_signals, "
    "decode$cname, encode$cname},\n")

TOPICS = Template("""
// Topic map from $topics_file (data, not code).
namespace topics {
constexpr int kCount = $count;
${bits}constexpr const char* kNames[kCount] = {$names};
constexpr const char* kKeys[kCount] = {$keys};
${lookups}}  // namespace topics
""")
TOPIC_LOOKUP = Template("""\
// Topics whose content the message $what.
inline uint32_t $fname(uint32_t id, bool extended = false) {
$extended_guard
  switch (id) {
${cases}    default: return 0;
  }
}
""")


def lines(items):
    """Lines for a $placeholder: each with its newline, nothing for an empty list."""
    return "".join(f"{x}\n" for x in items)


def cbool(b):
    return "true" if b else "false"


def gen_struct(msg):
    members = []
    for s in msg.sigs:
        mux = ""
        if s.is_multiplexer:
            mux = ", multiplexer"
        if s.mux_parent is not None:
            mux = f", present when {s.mux_parent.name} in {{{', '.join(map(str, s.mux_ids))}}}"
        members.append(f"  {s.ctype} {s.member} = {{}};  // {s.name} [{s.unit}] "
                       f"{s.start}|{s.length}@{0 if s.motorola else 1}{'-' if s.signed else '+'} "
                       f"({s.scale:g},{s.offset:g}){mux}")

    muxes = [s for s in msg.sigs if s.is_multiplexer]

    def raw_of(p):
        return f"mux_{p.index}"

    dec = []
    if msg.checksum:
        dec.append("    if (data[kLength - 1] != codec::toyotaChecksum(kId, data, kLength)) return DecodeStatus::kBadChecksum;")
    if not msg.wide and msg.sigs:
        if any(s.motorola for s in msg.sigs):
            dec.append("    const uint64_t be = codec::loadBe64(data, kLength);")
        if any(not s.motorola for s in msg.sigs):
            dec.append("    const uint64_t le = codec::loadLe64(data, kLength);")
    for p in muxes:
        dec.append(f"    const uint64_t mux_{p.index} = {p.extract(msg.wide)};")
    for s in msg.sigs:
        raw = s.extract(msg.wide) if not s.is_multiplexer else f"mux_{s.index}"
        expr = f"out->{s.member} = {s.raw_to_member(raw)};"
        cond = msg.presence(s, raw_of)
        dec.append(f"    {expr}" if cond == "true" else f"    if ({cond}) {expr} else out->{s.member} = {{}};")
    if not msg.sigs:
        dec.append("    (void)data; (void)out;")

    enc = ["    std::memset(data, 0, kLength);" if msg.wide else "    uint64_t be = 0, le = 0;"]
    for p in muxes:
        enc.append(f"    uint64_t mux_{p.index} = 0;")
        enc.append(f"    {p.member_to_raw(p.member, f'mux_{p.index}')}")
    for s in msg.sigs:
        if s.name == "CHECKSUM" and msg.checksum:
            continue
        cond = msg.presence(s, raw_of)
        if s.is_multiplexer:
            body = s.insert(f"mux_{s.index}", msg.wide)
        else:
            body = f"uint64_t r = 0; {s.member_to_raw(s.member, 'r')} {s.insert('r', msg.wide)}"
        enc.append(f"    {{ {body} }}" if cond == "true" else f"    if ({cond}) {{ {body} }}")
    if not msg.wide:
        enc += ["    codec::storeBe64(be, data, kLength);",
                "    uint8_t l[8];",
                "    codec::storeLe64(le, l, 8);",
                "    for (uint8_t i = 0; i < kLength; ++i) data[i] |= l[i];"]
    if msg.checksum:
        enc.append("    data[kLength - 1] = codec::toyotaChecksum(kId, data, kLength);")

    return STRUCT.substitute(
        name=msg.name, id_hex=f"{msg.id:X}", extended_note=", extended" if msg.extended else "",
        length=msg.length, checksum_note=", Toyota checksum" if msg.checksum else "", cname=msg.cname,
        extended=cbool(msg.extended), has_checksum=cbool(msg.checksum), name_literal=cstr(msg.name),
        members=lines(members), decode_body=lines(dec), encode_body=lines(enc))


def gen_dispatch(msgs):
    groups = []
    for ext in (False, True):
        group = [m for m in msgs if m.extended == ext]
        if group:
            cases = "".join(DISPATCH_CASE.substitute(id_hex=f"{m.id:X}", cname=m.cname) for m in group)
            groups.append(DISPATCH_GROUP.substitute(not_="" if ext else "!", cases=cases))
    return "".join(groups)


def gen_table(m):
    rows = []
    for s in m.sigs:
        mi = s.mux_parent.index if s.mux_parent is not None else -1
        mn = num(s.minimum) if s.minimum is not None else "-HUGE_VAL"
        mx = num(s.maximum) if s.maximum is not None else "HUGE_VAL"
        rows.append(f"  {{{cstr(s.name)}, {cstr(s.unit)}, {s.start}, {s.length}, {cbool(s.motorola)}, "
                    f"{cbool(s.signed)}, {cbool(s.is_float)}, {cbool(s.integer)}, "
                    f"{num(s.scale)}, {num(s.offset)}, {mn}, {mx}, {mi}, {cbool(s.is_multiplexer)}}},")
    if not m.sigs:
        rows.append("  {\"\", \"\", 0, 0, false, false, false, false, 1, 0, 0, 0, -1, false},")
    dec = []
    for s in m.sigs:
        cond = m.presence(s, lambda p: f"static_cast<uint64_t>(m.{p.member})")
        if s.ctype in ("double", "float"):
            set_ = f"v[{s.index}].value = m.{s.member}; v[{s.index}].ivalue = 0;"
        else:
            set_ = (f"v[{s.index}].value = static_cast<double>(m.{s.member}); "
                    f"v[{s.index}].ivalue = static_cast<int64_t>(m.{s.member});")
        dec.append(f"  v[{s.index}].present = {cond}; {set_}")
    enc = []
    for s in m.sigs:
        if s.ctype in ("double", "float"):
            enc.append(f"  m.{s.member} = static_cast<{s.ctype}>(v[{s.index}].value);")
        elif s.ctype == "bool":
            enc.append(f"  m.{s.member} = v[{s.index}].ivalue != 0;")
        else:
            enc.append(f"  m.{s.member} = static_cast<{s.ctype}>(v[{s.index}].ivalue);")
    if not m.sigs:
        enc.append("  (void)v;")
    return TABLE.substitute(cname=m.cname, signal_rows=lines(rows), generic_decode=lines(dec),
                            generic_encode=lines(enc))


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
    bits = [f"constexpr uint32_t k{camel(t['key'])} = 1u << {i};  // {t['name']}" for i, t in enumerate(topics)]
    feeds, triggers = {}, {}
    for i, t in enumerate(topics):
        for m in resolve(t.get("feeds", []), msgs, t["name"] + " feeds"):
            feeds[m] = feeds.get(m, 0) | (1 << i)
        for m in resolve(t.get("publish_on", []), msgs, t["name"] + " publish_on"):
            triggers[m] = triggers.get(m, 0) | (1 << i)
    lookups = []
    for fname, table, what in (("feeds", feeds, "feeds"), ("publishedOn", triggers, "publishes")):
        cases = [f"    case 0x{m.id:X}: return 0x{b:X}u;  // {m.name}"
                 for m, b in sorted(table.items(), key=lambda kv: kv[0].id) if not m.extended]
        guard = "  if (extended) return 0;" if not any(m.extended for m in table) else ""
        lookups.append(TOPIC_LOOKUP.substitute(what=what, fname=fname, extended_guard=guard, cases=lines(cases)))
    return TOPICS.substitute(
        topics_file=os.path.basename(path), count=len(topics), bits=lines(bits),
        names=", ".join(cstr(t["name"]) for t in topics), keys=", ".join(cstr(t["key"]) for t in topics),
        lookups="".join(lookups))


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
    base = os.path.basename(a.dbc)
    common = dict(ns=a.namespace, dbc_file=base)
    header = HEADER.substitute(
        common, dbc_file_literal=cstr(base), dbc_fnv1a64=f"{fnv1a64(a.dbc):016X}", message_count=len(msgs),
        structs="".join(gen_struct(m) + "\n" for m in msgs), dispatch_groups=gen_dispatch(msgs),
        topics=gen_topics(a.topics, msgs) if a.topics else "")
    source = SOURCE.substitute(
        common, include=a.include, tables="".join(gen_table(m) for m in msgs),
        message_rows="".join(MESSAGE_ROW.substitute(
            id_hex=f"{m.id:X}", extended=cbool(m.extended), name_literal=cstr(m.name), length=m.length,
            has_checksum=cbool(m.checksum), cname=m.cname, n_signals=len(m.sigs)) for m in msgs))
    for path, text in ((a.out_header, header), (a.out_source, source)):
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        with open(path, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
